"""Straight-line segments in the editor: the playhead, the ghosts and the curves show the joint
values solved along the line, not the joint-space curve between the keys; a line the arm cannot
follow opens, is marked on the strip and named in the status, and the editor keeps running."""

from dataclasses import replace

import numpy as np
import pygame
import pytest

from robopose.config.animation_file import load_animation
from robopose.model.kinematics import forward
from robopose.motion import LinePath as LineOf
from robopose.ui.state import initial_state
from robopose.ui.timeline.curves_data import sample_curves
from robopose.ui.timeline.panel import strip_layout
from robopose.ui.timeline.state import initial_timeline
from tests.config.test_straight_line_file import FILE, out_of_reach

from .dope_support import drive, press, release
from .timeline_support import OMX_FILE, omx_arm


def line_file(tmp_path, reachable: bool = True):
    """The straight move down of tests/config/test_straight_line_file.py: keys at 0, 1 and
    2.5 s, the segment after key 1 a line of end_effector (``reachable=False``: a line that
    passes out of the arm's reach)."""
    path = tmp_path / "line.yaml"
    path.write_text((FILE if reachable else out_of_reach()).format(arm=OMX_FILE))
    return path


def unreachable_line(tmp_path):
    return load_animation(line_file(tmp_path, reachable=False), omx_arm())


def opened(path):
    arm = omx_arm()
    animation = load_animation(path, arm)
    return replace(initial_state(arm), timeline=initial_timeline(arm, animation, path=path,
                                                                 arm_file=arm.source))


def scrubbed_to(state, t):
    """The state after a click on the strip's ruler at ``t`` [s], through the real loop."""
    lay = strip_layout(state)
    x = round(lay.time_to_x(t, state.timeline.span()))
    _, result = drive(state, [lambda: (press(x, lay.ruler_y + 5), release(x, lay.ruler_y + 5)),
                              None])
    return result.state


def test_scrubbing_a_straight_segment_shows_the_arm_on_the_line(tmp_path):
    state = opened(line_file(tmp_path))
    out = scrubbed_to(state, 1.75)
    ts = out.timeline
    t = ts.playhead
    assert 1.5 < t < 2.0
    animation, tree = ts.animation, ts.animation.tree
    on_line = animation.sample(t)
    joint_space = animation.timeline.sample(t)
    assert np.abs(on_line.q - joint_space.q).max() > 1e-3  # the two differ here
    assert ts.pose_at_playhead().q == pytest.approx(on_line.q, abs=1e-12)
    assert out.doc.pose.q == pytest.approx(on_line.q, abs=1e-9)
    start, end = (forward(tree, animation.sample(s).q)["end_effector"] for s in (1.0, 2.5))
    point = forward(tree, out.doc.pose.q)["end_effector"]
    along = end - start
    off = np.linalg.norm(np.cross(point - start, along)) / np.linalg.norm(along)
    assert off <= 1e-4 * tree.reach
    assert not ts.marks  # the line is followed: nothing to mark


def test_the_curves_view_plots_the_joint_values_solved_along_the_line(tmp_path):
    ts = opened(line_file(tmp_path)).timeline
    curves = sample_curves(ts.animation, ("joint2", "joint3"), 0.0, 2.5, derivatives=True)
    inside = (curves.times > 1.05) & (curves.times < 2.45)
    solved = ts.animation.sample_many(curves.times)[:, [1, 2]]
    assert curves.values == pytest.approx(solved, abs=1e-12)
    joint_space = ts.animation.timeline.sample_many(curves.times)[:, [1, 2]]
    assert np.abs(curves.values[inside] - joint_space[inside]).max() > 1e-3


def test_a_line_out_of_reach_opens_marked_and_the_editor_runs_on(tmp_path):
    state = opened(line_file(tmp_path, reachable=False))
    ts = state.timeline
    (mark,) = ts.marks
    assert mark.line and not mark.collision and mark.segment == 1
    assert 1.0 < mark.start <= mark.end == 2.5
    assert mark.label == "line of end_effector leaves the reach"
    assert "leaves the reachable space" in mark.detail and " m along the " in mark.detail
    out = scrubbed_to(state, 2.0)  # drawn, scrubbed and drawn again without an error
    ts = out.timeline
    # with no motion solved past the failure, the playhead shows the joint-space curve
    assert ts.pose_at_playhead().q == pytest.approx(
        ts.animation.timeline.sample(ts.playhead).q)
    curves = sample_curves(ts.animation, ("joint2",), 0.0, 2.5, derivatives=False)
    assert np.isfinite(curves.values).all()


def strip_words(state, monkeypatch) -> list[str]:
    """Every text the timeline strip draws for ``state``, its cached lane drawn afresh."""
    from robopose.ui.draw.style import DEFAULT_THEME
    from robopose.ui.timeline import view
    from robopose.ui.timeline.layer_cache import Layer

    said = []
    real_text = view.pr.text

    def text(surface, words, *args, **kwargs):
        said.append(words)
        return real_text(surface, words, *args, **kwargs)

    monkeypatch.setattr(view, "_LANE", Layer())  # drawn now, not taken from an earlier test
    monkeypatch.setattr(view.pr, "text", text)
    view.draw_timeline(pygame.Surface((1280, 800)), state.timeline, strip_layout(state),
                       DEFAULT_THEME)
    return said


def test_the_status_line_names_the_line_the_arm_cannot_follow(tmp_path, monkeypatch):
    said = strip_words(opened(line_file(tmp_path, reachable=False)), monkeypatch)
    assert "pre-flight: a straight line the arm cannot follow" in said


def test_the_strip_labels_a_straight_segment_as_a_line(tmp_path, monkeypatch):
    said = strip_words(opened(line_file(tmp_path)), monkeypatch)
    assert "ease · line of end_effector" in said  # the segment after key 1
    assert "smooth" in said  # the joint-space segment before it, as before


def test_shift_t_makes_a_segment_a_straight_line_saved_and_undone(tmp_path):
    from robopose.cli.edit_panels import AnimationFiles
    from robopose.ui.runner import Runner

    from .loop_support import key

    path = tmp_path / "moves.yaml"
    path.write_text(FILE.format(arm=OMX_FILE).replace("  path: {line: end_effector}   # straight down\n",
                                                      ""))
    state = opened(path)
    assert not state.timeline.animation.paths
    effectors = state.tree.effector_names
    frames = [lambda: key(pygame.K_PERIOD, "."), lambda: key(pygame.K_t, "T", pygame.KMOD_SHIFT),
              None]
    seen, result = drive(state, frames)
    ts = result.state.timeline
    assert seen[1].timeline.selected == 1
    assert dict(ts.animation.paths) == {1: LineOf(effectors[0])}
    assert ts.dirty and result.state.message.endswith(f"a straight line of {effectors[0]}")
    t = 1.75
    on_line = ts.animation.sample(t).q
    assert np.abs(on_line - ts.animation.timeline.sample(t).q).max() > 1e-3

    # every effector in turn, then joint by joint again; Ctrl+Z steps back; Ctrl+E saves
    cycle = [lambda: key(pygame.K_t, "T", pygame.KMOD_SHIFT)] * len(effectors)
    seen, result = drive(result.state, [*cycle, lambda: key(pygame.K_z, "", pygame.KMOD_CTRL),
                                        lambda: key(pygame.K_e, "", pygame.KMOD_CTRL), None, None],
                         runner=Runner(animations=AnimationFiles()))
    assert [dict(s.timeline.animation.paths).get(1) for s in seen[1:len(effectors) + 1]] == \
        [LineOf(e) for e in effectors[1:]] + [None]
    saved = result.state.timeline
    assert dict(saved.animation.paths) == {1: LineOf(effectors[-1])} and not saved.dirty
    text = path.read_text()
    assert f"path: {{line: {effectors[-1]}}}" in text
    assert load_animation(path, omx_arm()).paths == saved.animation.paths


def test_shift_t_on_the_last_key_or_a_step_says_why_and_changes_nothing(tmp_path):
    from dataclasses import replace as rep

    from robopose.motion import Interpolation
    from robopose.ui.spine import apply
    from robopose.ui.timeline import commands as tc

    state = opened(line_file(tmp_path))
    last = apply(state, tc.CycleLine(2))
    assert last.timeline.animation == state.timeline.animation
    assert last.message == "the last key frame has no segment after it"
    stepped = state.timeline.timeline.set_interpolation(0, Interpolation.STEP)
    animation = state.timeline.animation.with_timeline(stepped)
    state = rep(state, timeline=rep(state.timeline, animation=animation))
    out = apply(state, tc.CycleLine(0))
    assert out.timeline.animation == state.timeline.animation and "is a step" in out.message


def test_a_key_dragged_on_the_strip_rechecks_the_lines_once_on_release(tmp_path):
    from .dope_support import move

    state = opened(line_file(tmp_path, reachable=False))
    (before,) = state.timeline.marks
    lay = strip_layout(state)
    span = state.timeline.span()
    x, y = lay.time_to_x(2.5, span), lay.lane_mid
    later = lay.time_to_x(3.0, span)
    steps = [x + (later - x) * k / 4 for k in range(1, 5)]
    frames = [lambda: press(x, y), *[lambda v=v: move(v, y) for v in steps],
              lambda: release(later, y), None]
    seen, result = drive(state, frames)
    dragging = [s.timeline for s in seen[2:6]]
    assert all(ts.drag is not None for ts in dragging)
    assert [ts.timeline[2].time for ts in dragging][-1] > 2.5  # the key follows the pointer
    assert all(ts.marks == (before,) for ts in dragging)  # the line waits for the release
    (after,) = result.state.timeline.marks
    assert result.state.timeline.timeline[2].time == pytest.approx(3.0, abs=0.06)
    assert after.end == result.state.timeline.timeline[2].time and after != before


def test_alt_t_cycles_a_line_s_turn_saved_shown_and_undone(tmp_path, monkeypatch):
    """The bundled OpenMANIPULATOR-X (a base that turns: pitch is offered): the turn the
    effector's frame says, then free, direction, pitch, frame and back; the strip shows a turn
    given; Ctrl+Z steps back; Ctrl+E writes it."""
    from robopose.cli.edit_panels import AnimationFiles
    from robopose.motion.turns import Turn
    from robopose.ui.runner import Runner

    from .loop_support import key

    path = line_file(tmp_path)
    state = opened(path)
    alt_t = lambda: key(pygame.K_t, "", pygame.KMOD_ALT)  # noqa: E731
    frames = [lambda: key(pygame.K_PERIOD, "."), *[alt_t] * 5, None]
    seen, result = drive(state, frames)
    turns = [s.timeline.animation.paths[1].turn for s in seen[2:7]]  # each frame begins after a press
    assert turns == [Turn.FREE, Turn.DIRECTION, Turn.PITCH, Turn.FRAME, None]
    assert seen[4].message == ("segment after key 1: line of end_effector, turn pitch (the axis's tilt "
                               "in the arm's plane as the base turns)")
    assert result.state.message == ("segment after key 1: line of end_effector, turn as end_effector's "
                                    "frame says: direction (the effector's axis, slerped)")
    assert "ease · line of end_effector, pitch" in strip_words(seen[4], monkeypatch)
    seen, result = drive(result.state, [lambda: key(pygame.K_z, "", pygame.KMOD_CTRL),
                                        lambda: key(pygame.K_e, "", pygame.KMOD_CTRL), None, None],
                         runner=Runner(animations=AnimationFiles()))
    assert result.state.timeline.animation.paths[1] == LineOf("end_effector", Turn.FRAME)
    assert "path: {line: end_effector, turn: frame}" in path.read_text()


def test_alt_t_off_a_line_says_how_to_make_one(tmp_path):
    from robopose.ui.spine import apply
    from robopose.ui.timeline import commands as tc

    state = opened(line_file(tmp_path))
    out = apply(state, tc.CycleTurn(0))
    assert out.timeline.animation == state.timeline.animation
    assert out.message == "the segment after key 0 is not a straight line: Shift+T makes it one"
