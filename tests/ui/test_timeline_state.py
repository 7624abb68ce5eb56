"""Timeline state: derived views (span, onion poses, marks), edits with history, snapping."""

from dataclasses import replace

import pytest

from robopose.errors import ModelError
from robopose.motion import Animation, Timeline
from robopose.ui.timeline.state import (
    HISTORY_LIMIT,
    MIN_SPAN,
    clamp_playhead,
    edited,
    initial_timeline,
    marks_of,
    new_animation,
    preflight,
    snap,
)

from .timeline_support import OMX_FILE, omx_arm


def animation(t1=2.0, j1=0.5):
    arm = omx_arm()
    home = arm.named_pose("home")
    return Animation("arm.yaml", Timeline(arm.tree).add_pose(0.0, home).add_pose(
        t1, home.replace({"joint1": j1})))


def test_a_new_timeline_names_the_arm_file_and_is_clean():
    ts = initial_timeline(omx_arm(), arm_file=OMX_FILE)
    assert ts.animation.arm_path.name == OMX_FILE.name and not ts.dirty
    assert ts.pose_at_playhead() is None and ts.onion_poses() == ()
    assert ts.span() == MIN_SPAN


def test_an_animation_of_another_arm_is_refused():
    from robopose.model import Arm

    from .conftest import planar_tree

    with pytest.raises(ModelError, match="not the arm's"):
        initial_timeline(Arm("planar", planar_tree()), animation())


def test_edits_keep_a_bounded_history_and_skip_no_ops():
    ts = initial_timeline(omx_arm(), animation())
    assert edited(ts, ts.animation, "same").undo == ()
    for k in range(HISTORY_LIMIT + 3):
        ts = edited(ts, animation(1.0 + 0.01 * k), "moved")
    assert len(ts.undo) == HISTORY_LIMIT and ts.redo == ()


def test_marks_place_excesses_on_their_segment_with_the_joint():
    arm = omx_arm()
    report, marks = preflight(arm, animation(0.2, 1.5))
    assert not report.ok and marks == marks_of(report, animation(0.2, 1.5).timeline)
    assert {m.segment for m in marks} == {0} and {m.joint for m in marks} == {"joint1"}
    assert preflight(arm, new_animation(arm)) == (None, ())


def test_span_grows_with_the_animation_and_freezes_during_a_drag():
    ts = initial_timeline(omx_arm(), animation(5.0))
    assert ts.span() == pytest.approx(5.0 * 1.1 + 0.25)
    from robopose.ui.timeline.state import TimelineDrag, TimelineDragKind

    dragging = replace(ts, drag=TimelineDrag(TimelineDragKind.PLAYHEAD, 0.0, ts.animation, 9.0))
    assert dragging.span() == 9.0


def test_snap_and_clamp():
    assert snap(0.124) == pytest.approx(0.1) and snap(-1.0) == 0.0 and snap(0.33, 0) == 0.33
    ts = initial_timeline(omx_arm(), animation(2.0))
    assert clamp_playhead(ts, 5.0) == ts.span() and clamp_playhead(ts, 2.3) == 2.3
    assert clamp_playhead(ts, -1.0) == 0.0
    assert clamp_playhead(ts, float("nan")) == 0.0
