"""A few frames of the real loop on the SDL dummy driver, with posted events and a fake clock."""

from dataclasses import replace

import numpy as np
import pygame

from robopose.cli.edit import ConfigStorage as Storage
from robopose.config import dump_arm
from robopose.model import forward
from robopose.ui.app import run
from robopose.ui.editor import recovery
from robopose.ui.runner import Runner
from robopose.ui.state import Question

from .loop_support import FakeClock


def post(kind, **fields):
    pygame.event.post(pygame.event.Event(kind, **fields))


def test_runs_frames_and_saves_a_screenshot(planar_state, tmp_path):
    shot = tmp_path / "shot.png"
    result = run(planar_state, max_frames=3, clock=FakeClock(), fps=None, screenshot=shot)
    assert result.frames == 3 and len(result.frame_times) == 3
    assert pygame.image.load(str(shot)).get_size() == (1280, 800)


def test_double_click_then_drag_moves_the_arm(planar_state):
    s = planar_state
    tip = forward(s.tree, s.doc.pose)["tip"]
    x, y = (int(v) for v in s.camera.project(tip + np.array([-0.04, 0.06, 0]))[0])

    def script(frame, state):
        if frame == 0:
            post(pygame.MOUSEBUTTONDOWN, pos=(x, y), button=1)
            post(pygame.MOUSEBUTTONUP, pos=(x, y), button=1)
            post(pygame.MOUSEBUTTONDOWN, pos=(x, y), button=1)  # within the double-click time
            post(pygame.MOUSEBUTTONUP, pos=(x, y), button=1)
        elif frame == 1:
            post(pygame.MOUSEBUTTONDOWN, pos=(x, y), button=1)
        elif frame < 6:
            post(pygame.MOUSEMOTION, pos=(x - 8 * frame, y), rel=(-8, 0), buttons=(1, 0, 0))
        elif frame == 6:
            post(pygame.MOUSEBUTTONUP, pos=(x - 40, y), button=1)

    result = run(s, max_frames=8, clock=FakeClock(0.01), fps=None, before_frame=script)
    out = result.state
    target = out.doc.target("tip")
    assert target is not None
    assert np.linalg.norm(forward(out.tree, out.doc.pose)["tip"] - target.position) < 1e-3
    assert len(out.history.undo) == 2  # the new target, then the drag


def test_quit_with_unsaved_changes_asks_first(figure_state):
    from robopose.ui.editor import editing

    dirty = editing.save_pose(figure_state, "x")

    def script(frame, state):
        if frame == 0:
            post(pygame.KEYDOWN, key=pygame.K_q, mod=pygame.KMOD_CTRL, unicode="")
        if frame == 2:
            assert state.question is Question.QUIT
            post(pygame.KEYDOWN, key=pygame.K_d, mod=0, unicode="")  # discard and quit

    result = run(dirty, max_frames=10, clock=FakeClock(), fps=None, before_frame=script)
    assert result.state.quit and result.frames == 3  # quits in the frame that got the answer


def test_save_and_autosave_effects_write_files(figure_state, tmp_path):
    from robopose.ui.editor import editing, session

    config, rec = tmp_path / "figure.yaml", tmp_path / ".figure.recovery.yaml"
    s = replace(figure_state, path=config, recovery=rec)
    s = editing.save_pose(s, "lean")
    s = Runner(storage=Storage()).carry_out(session.tick(s, 100.0))
    assert rec.exists()
    back = recovery.decode(rec.read_text(), Storage().parse_arm)
    assert [n for n, _ in back.arm.poses] == ["wave", "lean"]
    s = Runner(storage=Storage()).carry_out(session.save(s))
    assert config.exists() and not rec.exists() and not s.dirty
    assert "saved" in s.message


def test_a_recovery_file_is_offered_at_start(figure_state, tmp_path):
    from robopose.ui.editor import editing

    rec = tmp_path / ".figure.recovery.yaml"
    newer = editing.save_pose(figure_state, "lean").doc
    recovery.write_atomic(rec, recovery.encode(newer, dump_arm))

    def script(frame, state):
        if frame == 1:
            post(pygame.KEYDOWN, key=pygame.K_y, mod=0, unicode="")

    s = replace(figure_state, recovery=rec)
    result = run(s, storage=Storage(), max_frames=3, clock=FakeClock(), fps=None,
                 before_frame=script)
    assert [n for n, _ in result.state.library] == ["wave", "lean"]
    assert result.state.dirty


def test_an_unsaved_animation_survives_a_crash(figure_state, tmp_path):
    from robopose.ui.editor import session
    from robopose.ui.timeline import edit as te

    rec = tmp_path / ".figure.recovery.yaml"
    s = replace(figure_state, recovery=rec)
    ts = te.apply_timeline(s.timeline, te.AddKey(s.tree.pose(waist=0.3)))
    ts = te.apply_timeline(te.apply_timeline(ts, te.Scrub(1.0)), te.AddKey(s.tree.pose()))
    edited = replace(s, timeline=replace(ts, path=tmp_path / "dance.yaml"))
    Runner(storage=Storage()).carry_out(session.tick(edited, 100.0))  # then the editor dies
    assert rec.exists()

    def script(frame, state):
        if frame == 1:
            post(pygame.KEYDOWN, key=pygame.K_y, mod=0, unicode="")

    result = run(s, storage=Storage(), max_frames=3, clock=FakeClock(), fps=None,
                 before_frame=script)
    back = result.state.timeline
    assert back.animation == edited.timeline.animation and len(back.timeline) == 2
    assert back.path == tmp_path / "dance.yaml" and back.dirty


def test_failed_save_is_a_message(figure_state, tmp_path):
    from robopose.ui.editor import session

    s = replace(figure_state, path=tmp_path / "missing" / "dir" / "x.yaml")
    blocked = tmp_path / "missing"
    blocked.write_text("a file where a folder should be")
    s = Runner(storage=Storage()).carry_out(session.save(s))
    assert "save failed" in s.message
