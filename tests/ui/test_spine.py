"""The spine: every kind of command in the one union reaches its part of the state through
``apply``, effects the panels queue join the one queue, and the undo focus follows the edit."""

from dataclasses import replace
from pathlib import Path
from typing import get_args

import pytest

from robopose.ui import commands as c
from robopose.ui import effects as fx
from robopose.ui.chrome import commands as cc
from robopose.ui.chrome.state import ContextMenu
from robopose.ui.document import AimPreset
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.effects import CaptureTarget
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.state import LinkStatus, SidePage
from robopose.ui.spine import apply
from robopose.ui.state import EntryPurpose, Question, initial_state
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.panel import strip_layout
from robopose.ui.timeline.state import Focus

from .calibration_support import calibration_cases
from .dope_support import dope_cases
from .timeline_support import omx_arm


@pytest.fixture(scope="module")
def base():
    """The OpenMANIPULATOR-X with two key frames (0 s and 2 s), the playhead at 1 s, connected
    (in the state: the runner is not involved here), joint1 selected."""
    state = apply(initial_state(omx_arm()), c.KeyFromPose())
    state = replace(state, timeline=replace(state.timeline, playhead=2.0))
    state = apply(state, c.SetJoint("joint1", 0.5))
    state = apply(state, c.KeyFromPose())
    state = replace(state, timeline=replace(state.timeline, playhead=1.0), selected="joint1",
                    hardware=replace(state.hardware, status=LinkStatus.CONNECTED), effects=())
    return state


def _mid(state):
    x, y, w, h = state.layout.viewport
    return x + w / 2, y + h / 2


def _strip(state, t):
    lay = strip_layout(state)
    return lay.time_to_x(t, state.timeline.span()), lay.lane_mid, lay


def changed(field):
    return lambda before, after: getattr(after, field) != getattr(before, field)


def timeline(field):
    return lambda b, a: getattr(a.timeline, field) != getattr(b.timeline, field)


def queued(kind):
    return lambda b, a: any(isinstance(e, kind) for e in a.effects)


def message(words):
    return lambda b, a: words in a.message


def _cases(s):
    """(command, what must hold after it) for one command of every kind."""
    x, y = _mid(s)
    sx, sy, lay = _strip(s, 2.0)
    pose = s.doc.pose.replace({"joint2": 0.3})
    report = replace(s.hardware, message="connected to sim://", clamps=3)
    return [
        (c.Press(x, y), lambda b, a: a.drag is not None),
        (c.Motion(x + 30, y), lambda b, a: a.camera != b.camera or a.hovered != b.hovered
         or a.doc != b.doc or a.chrome.pointer == (x + 30, y)),  # over nothing: noted (tooltips)
        (c.Release(x, y), lambda b, a: a.drag is None),
        (c.DoubleClick(x, y), lambda b, a: len(a.doc.targets) == 1),
        (c.Wheel(x, y, 2.0), lambda b, a: a.camera.scale > b.camera.scale),
        (c.SelectJoint(1), lambda b, a: a.selected == "joint2"),
        (c.Nudge(1, False), lambda b, a: a.doc.pose["joint1"] > b.doc.pose["joint1"]),
        (c.SetJoint("joint3", 0.2), lambda b, a: a.doc.pose["joint3"] == pytest.approx(0.2)),
        (c.SolveStep(), message("no targets")),
        (c.SolveFull(), message("no targets")),
        (c.ToggleAvoidance(), lambda b, a: a.avoid is not b.avoid),
        (c.RemoveSelectedTarget(), message("no target")),
        (c.ScaleWeight(2.0), message("select a target")),
        (c.SetView(ViewPreset.TOP), changed("camera")),
        (c.FitView(), lambda b, a: apply(replace(b, camera=b.camera.zoom(3.0)), c.FitView())
         .camera.scale < b.camera.zoom(3.0).scale),
        (c.Resize(1024, 700), lambda b, a: a.layout.width == 1024),
        (c.BeginEntry(EntryPurpose.JOINT_VALUE), lambda b, a: a.entry is not None),
        (c.EntryInput("x"), lambda b, a: a == b),  # no entry open
        (c.EntryBackspace(), lambda b, a: a == b),
        (c.EntryCommit(), lambda b, a: a == b),
        (c.Answer(True), lambda b, a: a == b),  # no question open
        (c.Cancel(), lambda b, a: a.selected_target is None),
        (c.Undo(), lambda b, a: a.timeline.undo != b.timeline.undo),  # the timeline was last
        (c.Redo(), message("nothing to redo")),
        (c.ToggleHelp(), lambda b, a: a.help),
        (c.RequestQuit(), lambda b, a: a.question is Question.QUIT),
        (c.CycleTargetEffector(1), message("select a target first")),
        (c.AimTarget(AimPreset.DOWN), message("select a target first")),
        (c.CopyPose(), queued(fx.CopyText)),
        (c.PastePose(), queued(fx.ReadClipboard)),
        (c.Copied("pose", False), message("own clipboard")),
        (c.Pasted("{joint2: 0.4}"), lambda b, a: a.doc.pose["joint2"] == pytest.approx(0.4)),
        (c.SaveAndQuit(), message("save it as (Ctrl+Shift+E)")),
        (c.Save(), message("no file")),
        (c.Saved(s.doc), message("saved")),
        (c.Failed("disk full"), message("disk full")),
        (c.Tick(100.0), lambda b, a: a == b),  # no recovery file to write
        (c.OfferRestore(s.doc), lambda b, a: a.question is Question.RESTORE),
        (c.LibrarySelect(1), lambda b, a: a.library_index == 1),
        (c.LibraryApply(), message("applied")),
        (c.LibraryDelete(), lambda b, a: a.question is Question.DELETE_POSE),
        (c.MirrorPose(), message("mirror")),
        (c.AddChildJoint(), lambda b, a: len(a.tree) == len(b.tree) + 1),
        (c.RemoveSelectedJoint(), lambda b, a: a.question is Question.REMOVE_JOINT),
        (c.CycleKind(), lambda b, a: a.tree.joint("joint1").kind != b.tree.joint("joint1").kind),
        (c.KeyFromPose(), lambda b, a: len(a.timeline.timeline) == 3),
        (c.KeyFromLibrary(), lambda b, a: len(a.timeline.timeline) == 3),
        (c.TeachSelected(), lambda b, a: a.effects == (fx.ReleaseServos(("joint1",)),)),
        (c.TorqueSelected(), lambda b, a: a.effects == (fx.Torque(True, ("joint1",)),)),
        (c.ToggleSidePage(), lambda b, a: a.side is SidePage.HARDWARE),
        (c.HardwareReport(report), lambda b, a: a.hardware.clamps == 3
         and a.message == "connected to sim://"),
        (c.CapturedPose(pose, CaptureTarget.KEY), lambda b, a: len(a.timeline.timeline) == 3
         and a.timeline.timeline.sample(1.0)["joint2"] == pytest.approx(0.3)),
        (tc.AddKey(pose), lambda b, a: len(a.timeline.timeline) == 3),
        (tc.AddLibraryKey("rest", omx_arm().named_pose("rest")),
         lambda b, a: len(a.timeline.timeline) == 3),
        (tc.KeyFromInterpolated(), lambda b, a: len(a.timeline.timeline) == 3),
        (tc.DeleteKey(0), lambda b, a: len(a.timeline.timeline) == 1),
        (tc.SelectKey(1), lambda b, a: a.timeline.selected != b.timeline.selected
         and a.timeline.playhead == a.timeline.timeline[a.timeline.selected].time),
        (tc.SetInterpolation(index=0), lambda b, a: a.timeline.timeline[0].interpolation
         != b.timeline.timeline[0].interpolation),
        (tc.SetHold(0.5, 0), lambda b, a: a.timeline.timeline[0].hold == 0.5),
        (tc.CycleLine(0), lambda b, a: a.timeline.animation.paths[0].effector == "end_effector"),
        (tc.CycleTurn(0), lambda b, a: a.message.startswith("the segment after key 0 is not a straight")),
        (tc.MoveKey(1, 3.0), lambda b, a: a.timeline.timeline[1].time == 3.0),
        (tc.Scrub(2.0), lambda b, a: a.doc.pose["joint1"] == pytest.approx(0.5)),
        (tc.TogglePlay(), lambda b, a: a.timeline.playback.playing),
        (tc.ToggleLoop(), lambda b, a: a.timeline.repeats is not b.timeline.repeats),
        (tc.ChangeSpeed(1), lambda b, a: a.timeline.playback.speed > 1.0),
        (tc.Advance(0.5), lambda b, a: a == b),  # not playing
        (tc.ToggleOnion(), timeline("onion")),
        (tc.Retime(), message("nothing exceeds")),
        (tc.TimelineUndo(), timeline("undo")),
        (tc.TimelineRedo(), message("nothing to redo")),
        (tc.StripPress(sx, sy, lay), lambda b, a: a.timeline.drag is not None),
        (tc.StripMotion(sx, sy, lay), lambda b, a: a == b),  # no strip drag
        (tc.StripRelease(), lambda b, a: a == b),
        (tf.OpenFile(Path("other.yaml")), lambda b, a: a.question
         is Question.DISCARD_ANIMATION_OPEN),
        (tf.OpenRecent(0), message("no recent")),
        (tf.NewAnimation(), lambda b, a: a.question is Question.DISCARD_ANIMATION_NEW),
        (tf.SaveAnimation(), message("save as")),
        (tf.SaveAnimationAs(Path("/tmp/a.yaml")), queued(fx.WriteAnimation)),
        (tf.RenderFrames(Path("/tmp/frames")), queued(fx.RenderAnimation)),
        (tf.TimelineAnswer(False), message("kept")),
        (tf.Opened(s.timeline.animation, Path("/tmp/a.yaml")),
         lambda b, a: a.timeline.path == Path("/tmp/a.yaml")),
        (tf.SavedAnimation(replace(s.timeline.animation, source=Path("/tmp/a.yaml"))),
         lambda b, a: not a.timeline.dirty),
        (tf.FileFailed("open failed: no such file"), message("no such file")),
        (tf.RenderProgress(2, 6), lambda b, a: a.timeline.render_progress == (2, 6)),
        (hs.SelectPort(1), lambda b, a: "disconnect before" in a.hardware.message),
        (hs.RefreshPorts(), queued(fx.ListPorts)),
        (hs.ToggleConnect(), queued(fx.Disconnect)),
        (hs.SetTorque(False), lambda b, a: a.effects == (fx.Torque(False, None),)),
        (hs.ToggleLive(), queued(fx.Live)),
        (hs.Teach(None), queued(fx.ReleaseServos)),
        (hs.Capture(CaptureTarget.LIBRARY), queued(fx.CaptureMeasured)),
        (hs.PlayOnBus(), queued(fx.PlayOnServos)),
        (hs.ToggleRecord(), lambda b, a: "record in teach mode" in a.hardware.message),
        (hs.CycleRecordTolerance(), lambda b, a: a.hardware.record_tolerance == 1.0),
        (hs.Stop(), lambda b, a: a.effects == (fx.Hold(),) and "STOP" in a.message),
        (cc.OpenMenu(2), lambda b, a: a.chrome.open_menu == 2),
        (cc.ClosePopups(), lambda b, a: not a.chrome.popup),
        (cc.LibraryChoose(1), lambda b, a: a.library_index == 1),
        (cc.OpenPoseMenu(1, 900, 600), lambda b, a: a.chrome.context == ContextMenu(1, 900, 600)),
        (cc.ApplyMirrored(), message("no mirror map")),
        (cc.LibraryDragStart(0, 990, 700), lambda b, a: a.chrome.library_drag is not None),
        (cc.LibraryDragMove(990, 650), lambda b, a: a.chrome.library_drag is None),  # none began
        (cc.LibraryDragEnd(), lambda b, a: a.chrome.library_drag is None),
        (cc.HighlightEntry(3), lambda b, a: a.chrome.highlight is None),  # no menu open
        *calibration_cases(s),
        *dope_cases(s),  # the dope sheet's, curves view's and transport's
    ]


def test_the_cases_cover_every_command_kind(base):
    assert {type(command) for command, _ in _cases(base)} == set(get_args(c.Command))


@pytest.mark.parametrize("index", range(len(get_args(c.Command))))
def test_every_command_kind_reaches_its_part_of_the_state(base, index):
    command, holds = _cases(base)[index]
    after = apply(base, command)
    assert holds(base, after), command


def test_panel_effects_join_the_one_queue(base):
    out = apply(base, tf.SaveAnimationAs(Path("/tmp/a.yaml")))
    assert not out.timeline.effects and isinstance(out.effects[-1], fx.WriteAnimation)
    out = apply(out, hs.Stop())
    assert not out.hardware.effects and out.effects[-1] == fx.Hold()


def test_undo_focus_follows_the_last_edit(base):
    out = apply(base, c.SetJoint("joint2", 0.2))
    assert out.focus is Focus.EDITOR
    out = apply(out, tc.SetHold(0.5, 0))
    assert out.focus is Focus.TIMELINE
    undone = apply(out, c.Undo())
    assert undone.timeline.timeline[0].hold == 0 and undone.focus is Focus.TIMELINE


def test_a_modal_prompt_lets_only_its_own_commands_and_the_stop_through(base):
    asking = replace(base, question=Question.QUIT)
    assert apply(asking, c.Nudge(1, False)) == asking
    assert apply(asking, tc.TogglePlay()) == asking
    assert apply(asking, hs.Stop()).effects == (fx.Hold(),)
    assert apply(asking, c.Answer(False)).question is None


def test_the_timeline_is_never_none(base):
    assert initial_state(omx_arm()).timeline is not None
    with pytest.raises(TypeError):
        type(base)(doc=base.doc, saved=base.saved, camera=base.camera)  # timeline is required
