"""Session logic: views, undo/redo, saving, autosave, questions and quitting."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from robopose.ui import effects as fx
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.editor import posing, session
from robopose.ui.state import Question


def test_set_view_and_fit(omx_state):
    s = session.set_view(omx_state, ViewPreset.TOP)
    assert s.camera.elevation == pytest.approx(np.pi / 2)
    zoomed = replace(s, camera=s.camera.zoom(5.0))
    assert session.fit_view(zoomed).camera.scale == pytest.approx(s.camera.scale)


def test_zoom_only_inside_the_viewport(omx_state):
    assert session.zoom(omx_state, 100, 100, 1).camera.scale > omx_state.camera.scale
    assert session.zoom(omx_state, 1250, 100, 1) is omx_state  # over the panel


def test_resize_changes_layout_and_camera(omx_state):
    s = session.resize(omx_state, 1600, 1000)
    assert s.layout.width == 1600
    assert (s.camera.width, s.camera.height) == s.layout.viewport[2:]


def test_undo_redo_walks_the_history(planar_state):
    s = replace(planar_state, selected="j1")
    a = posing.nudge(s, 1, False)
    b = posing.nudge(a, 1, False)
    u = session.undo(b)
    assert u.doc == a.doc
    u2 = session.undo(u)
    assert u2.doc == s.doc
    assert "nothing to undo" in session.undo(u2).message
    r = session.redo(session.redo(u2))
    assert r.doc == b.doc
    assert "nothing to redo" in session.redo(r).message
    # a new edit clears the redo stack
    assert posing.nudge(u, 5, False).history.redo == ()


def test_undo_drops_selections_that_no_longer_exist(planar_state):
    from robopose.ui.editor import editing

    s = editing.add_child_joint(replace(planar_state, selected="j3"))
    assert s.selected == "j3_child"
    assert session.undo(s).selected is None


def test_save_asks_the_app_and_saved_clears_dirty(figure_state, tmp_path):
    from robopose.ui.editor import editing

    s = replace(figure_state, path=tmp_path / "fig.yaml", recovery=tmp_path / ".fig.rec")
    s = editing.save_pose(s, "pose2")
    assert s.dirty
    s = session.save(s)
    (effect,) = s.effects
    assert isinstance(effect, fx.WriteArm) and effect.path == tmp_path / "fig.yaml"
    written = replace(effect.arm, source=effect.path)
    s = session.saved(replace(s, effects=()), replace(s.doc, arm=written))
    assert not s.dirty and "saved" in s.message
    assert [type(e) for e in s.effects] == [fx.DeleteRecovery]


def test_save_without_a_path(figure_state):
    assert "no file" in session.save(replace(figure_state, path=None)).message


def test_autosave_only_with_unsaved_work_and_after_the_period(planar_state, tmp_path):
    s = replace(planar_state, recovery=tmp_path / "r.yaml", selected="j1")
    assert session.tick(s, 100.0).effects == ()  # nothing unsaved
    s = posing.nudge(s, 1, False)
    ticked = session.tick(replace(s, last_autosave=95.0), 100.0)
    assert ticked.effects == ()  # too soon
    ticked = session.tick(replace(s, last_autosave=80.0), 100.0)
    assert isinstance(ticked.effects[0], fx.WriteRecovery)
    assert ticked.effects[0].doc == s.doc and ticked.last_autosave == 100.0


def test_quit_asks_when_dirty(figure_state):
    from robopose.ui.editor import editing

    assert session.request_quit(figure_state).quit
    dirty = editing.save_pose(figure_state, "x")
    asked = session.request_quit(dirty)
    assert asked.question is Question.QUIT and not asked.quit
    assert not session.answer(asked, False).quit
    assert session.answer(asked, True).quit


def test_restore_offer(planar_state, tmp_path):
    other = replace(planar_state.doc, pose=planar_state.tree.pose(j1=0.7))
    s = replace(planar_state, recovery=Path(tmp_path / "r.yaml"))
    s = session.offer_restore(s, other)
    assert s.question is Question.RESTORE
    yes = session.answer(s, True)
    assert yes.doc == other and yes.question is None
    assert session.undo(yes).doc == planar_state.doc
    no = session.answer(s, False)
    assert no.doc == planar_state.doc
    assert [type(e) for e in no.effects] == [fx.DeleteRecovery]


def keyed(state, path=None):
    """``state`` with an unsaved key frame on the timeline (the animation belongs to ``path``)."""
    from robopose.ui.timeline import edit as te

    ts = replace(state.timeline, path=path)
    ts = te.apply_timeline(ts, te.AddKey(state.tree.pose(j1=0.4)))
    assert ts.dirty
    return replace(state, timeline=ts)


def test_autosave_keeps_an_unsaved_animation(planar_state, tmp_path):
    s = replace(planar_state, recovery=tmp_path / "r.yaml")
    s = keyed(s, tmp_path / "wave.yaml")
    (effect,) = session.tick(s, 100.0).effects  # the arm is saved; the animation is not
    assert isinstance(effect, fx.WriteRecovery) and effect.doc == s.doc
    assert effect.animation == s.timeline.animation
    assert effect.animation.source == tmp_path / "wave.yaml"
    dragging = replace(s, timeline=replace(s.timeline, drag=object()))
    assert session.tick(dragging, 100.0).effects == ()
    nudged = posing.nudge(replace(planar_state, recovery=tmp_path / "r.yaml", selected="j1"), 1,
                          False)
    assert session.tick(nudged, 100.0).effects[0].animation is None  # a saved animation


def test_restoring_brings_the_animation_back(planar_state, tmp_path):
    wanted = keyed(planar_state, tmp_path / "wave.yaml").timeline.animation
    wanted = replace(wanted, source=tmp_path / "wave.yaml")
    other = replace(planar_state.doc, pose=planar_state.tree.pose(j1=0.7))
    s = session.offer_restore(replace(planar_state, recovery=tmp_path / "r.yaml"), other, wanted)
    yes = session.answer(s, True)
    ts = yes.timeline
    assert yes.doc == other and ts.animation == wanted and ts.path == tmp_path / "wave.yaml"
    assert ts.dirty and ts.undo[-1] == planar_state.timeline.animation
    assert yes.pending_animation is None and "animation" in yes.message
    no = session.answer(s, False)
    assert no.timeline.animation == planar_state.timeline.animation


def test_saving_the_arm_keeps_the_recovery_of_an_unsaved_animation(planar_state, tmp_path):
    s = keyed(replace(planar_state, recovery=tmp_path / "r.yaml", last_autosave=99.0))
    out = session.saved(s, s.doc)
    assert out.effects == ()  # the recovery file stays, and is rewritten at the next tick
    assert isinstance(session.tick(out, 100.0).effects[0], fx.WriteRecovery)


def test_cancel_closes_things_in_order(planar_state):
    from robopose.ui.state import Entry, EntryPurpose

    s = replace(planar_state, help=True, entry=Entry(EntryPurpose.JOINT_VALUE, "1"))
    s = session.cancel(s)
    assert s.entry is None and s.help
    s = session.cancel(s)
    assert not s.help
    assert session.toggle_help(s).help


def test_the_recovery_file_goes_once_everything_is_saved(planar_state, tmp_path):
    s = keyed(replace(planar_state, recovery=tmp_path / "r.yaml"))
    s = session.tick(s, 100.0)
    assert isinstance(s.effects[0], fx.WriteRecovery) and s.recovery_written
    ts = s.timeline
    saved = replace(s, effects=(), timeline=replace(ts, saved=ts.animation))  # Ctrl+E went out
    (effect,) = session.tick(saved, 110.0).effects
    assert isinstance(effect, fx.DeleteRecovery)
    assert session.tick(session.tick(saved, 110.0), 120.0).effects == (effect,)  # only once
