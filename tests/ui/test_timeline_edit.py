"""Timeline commands on states without pygame: keys, retiming, holds, playback, undo."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.motion import Interpolation
from robopose.ui.timeline import edit as te
from robopose.ui.timeline.layout import StripLayout
from robopose.ui.timeline.state import TimelineDragKind, initial_timeline

from .timeline_support import OMX_FILE, omx_arm


@pytest.fixture
def ts():
    return initial_timeline(omx_arm(), arm_file=OMX_FILE)


def pose(**values):
    return omx_arm().named_pose("home").replace(values)


def two_keys(ts, t1=2.0, j1=0.5):
    ts = te.apply_timeline(ts, te.AddKey(pose()))
    ts = te.apply_timeline(ts, te.Scrub(t1))
    # The playhead stops at the end of the motion; a new key goes past it.
    ts = te.apply_timeline(ts, te.MoveKey(0, 0.0))
    from dataclasses import replace

    ts = replace(ts, playhead=t1)
    return te.apply_timeline(ts, te.AddKey(pose(joint1=j1)))


def test_add_key_at_playhead_from_current_pose(ts):
    ts = two_keys(ts)
    assert [k.time for k in ts.timeline.keys] == [0.0, 2.0]
    assert ts.timeline.sample(2.0)["joint1"] == pytest.approx(0.5)
    assert ts.selected == 1 and ts.dirty and len(ts.undo) == 2


def test_a_key_at_an_existing_key_replaces_its_pose(ts):
    ts = two_keys(ts)
    ts = te.apply_timeline(ts, te.AddKey(pose(joint1=-0.3)))
    assert len(ts.timeline) == 2
    assert ts.timeline.sample(2.0)["joint1"] == pytest.approx(-0.3)


def test_library_key_refers_to_the_pose_by_name(ts):
    ts = te.apply_timeline(ts, te.AddLibraryKey("rest", omx_arm().named_pose("rest")))
    assert ts.timeline[0].pose == "rest"
    assert "rest" in ts.timeline.library


def test_key_from_interpolated_pose(ts):
    ts = two_keys(ts)
    from dataclasses import replace

    ts = replace(ts, playhead=1.0)
    expected = ts.timeline.sample(1.0)
    ts = te.apply_timeline(ts, te.KeyFromInterpolated())
    assert [k.time for k in ts.timeline.keys] == [0.0, 1.0, 2.0]
    assert ts.timeline.sample(1.0)["joint1"] == pytest.approx(expected["joint1"])


def test_delete_set_interpolation_and_hold(ts):
    ts = two_keys(ts)
    ts = te.apply_timeline(ts, te.SetInterpolation(Interpolation.LINEAR, 0))
    assert ts.timeline[0].interpolation is Interpolation.LINEAR
    ts = te.apply_timeline(ts, te.SetInterpolation(None, 0))  # cycles on
    assert ts.timeline[0].interpolation is Interpolation.STEP
    ts = te.apply_timeline(ts, te.SetHold(0.5, 0))
    assert ts.timeline[0].hold == 0.5 and ts.timeline[1].time == pytest.approx(2.5)
    ts = te.apply_timeline(ts, te.DeleteKey(1))
    assert len(ts.timeline) == 1 and ts.selected == 0


def test_bad_hold_is_a_message_not_an_error(ts):
    ts = two_keys(ts)
    out = te.apply_timeline(ts, te.SetHold(-1.0, 0))
    assert out.animation == ts.animation and "hold" in out.message


def test_every_edit_undoes_and_redoes(ts):
    states = [ts]
    for command in (te.AddKey(pose()), te.SetHold(0.25, 0), te.SetInterpolation(None, 0),
                    te.ToggleLoop()):
        states.append(te.apply_timeline(states[-1], command))
    out = states[-1]
    for expected in reversed(states[:-1]):
        out = te.apply_timeline(out, te.TimelineUndo())
        assert out.animation == expected.animation
    for expected in states[1:]:
        out = te.apply_timeline(out, te.TimelineRedo())
        assert out.animation == expected.animation


def test_dragging_a_key_retimes_it_in_one_undo_step(ts):
    ts = two_keys(ts)
    layout = StripLayout(0, 600, 980, 150)
    span = ts.span()
    x = layout.time_to_x(2.0, span)
    ts = te.apply_timeline(ts, te.StripPress(x, layout.lane_mid, layout))
    assert ts.drag.kind is TimelineDragKind.KEY and ts.selected == 1
    for dx in (10, 40, 80):
        ts = te.apply_timeline(ts, te.StripMotion(x + dx, layout.lane_mid, layout))
    ts = te.apply_timeline(ts, te.StripRelease())
    moved = ts.timeline[1].time
    assert moved == pytest.approx(layout.x_to_time(x + 80, span) - layout.x_to_time(x, span) + 2.0,
                                  abs=0.03)
    undone = te.apply_timeline(ts, te.TimelineUndo())
    assert undone.timeline[1].time == 2.0
    assert undone.undo == ts.undo[:-1]


def test_a_key_cannot_be_dragged_into_a_neighbours_hold(ts):
    ts = two_keys(ts)
    ts = te.apply_timeline(ts, te.SetHold(1.0, 0))  # key 1 now at 3 s
    layout = StripLayout(0, 600, 980, 150)
    span = ts.span()
    x = layout.time_to_x(3.0, span)
    ts = te.apply_timeline(ts, te.StripPress(x, layout.lane_mid, layout))
    ts = te.apply_timeline(ts, te.StripMotion(layout.time_to_x(0.5, span), layout.lane_mid, layout))
    assert ts.timeline[1].time > ts.timeline[0].departure


def test_scrubbing_on_the_ruler_moves_the_playhead(ts):
    ts = two_keys(ts)
    steps = len(ts.undo)
    layout = StripLayout(0, 600, 980, 150)
    span = ts.span()
    ts = te.apply_timeline(ts, te.StripPress(layout.time_to_x(0.5, span), layout.ruler_y + 5,
                                             layout))
    ts = te.apply_timeline(ts, te.StripMotion(layout.time_to_x(1.5, span), layout.ruler_y + 5,
                                              layout))
    assert ts.playhead == pytest.approx(1.5, abs=0.01)
    ts = te.apply_timeline(ts, te.StripRelease())
    assert ts.drag is None and len(ts.undo) == steps  # scrubbing is not an edit


def test_play_advances_with_the_time_passed_in_and_stops_at_the_end(ts):
    ts = two_keys(ts)
    from dataclasses import replace

    ts = replace(ts, playhead=0.0)
    ts = te.apply_timeline(ts, te.TogglePlay())
    ts = te.apply_timeline(ts, te.Advance(0.5))
    assert ts.playhead == pytest.approx(0.5)
    ts = te.apply_timeline(ts, te.ChangeSpeed(+2))  # 1 → 2x
    assert ts.playback.speed == 2.0
    ts = te.apply_timeline(ts, te.Advance(0.5))
    assert ts.playhead == pytest.approx(1.5)
    ts = te.apply_timeline(ts, te.Advance(1.0))
    assert ts.playhead == 2.0 and not ts.playback.playing


def test_looping_playback_wraps(ts):
    ts = two_keys(ts)
    from dataclasses import replace

    ts = te.apply_timeline(replace(ts, playhead=0.0), te.ToggleLoop())
    ts = te.apply_timeline(ts, te.TogglePlay())
    ts = te.apply_timeline(ts, te.Advance(2.5))
    assert ts.playback.playing and ts.playhead == pytest.approx(0.5)


@given(st.lists(st.floats(0.0, 0.2), min_size=1, max_size=30), st.sampled_from([0.25, 1.0, 4.0]))
def test_playhead_stays_within_the_animation(steps, speed):
    ts = two_keys(initial_timeline(omx_arm()))
    from dataclasses import replace

    ts = replace(ts, playhead=0.0)
    ts = te.apply_timeline(replace(ts, playback=replace(ts.playback, speed=speed)), te.TogglePlay())
    for dt in steps:
        ts = te.apply_timeline(ts, te.Advance(dt))
        assert 0.0 <= ts.playhead <= ts.duration


def test_preflight_marks_name_the_joint_and_retime_fixes_them(ts):
    ts = two_keys(ts, t1=0.2, j1=1.5)  # joint1 1.5 rad in 0.2 s: far over its 2 rad/s cap
    assert ts.marks and all(m.segment == 0 for m in ts.marks)
    assert any(m.joint == "joint1" and "joint1" in m.label for m in ts.marks)
    ts = te.apply_timeline(ts, te.Retime())
    assert ts.report.ok and not ts.marks
    assert ts.timeline[1].time > 0.2 * 1.5 / 2.0 * 2
    assert te.apply_timeline(ts, te.TimelineUndo()).marks


def test_select_key_steps_through_keys_and_moves_the_playhead(ts):
    ts = two_keys(ts)
    from dataclasses import replace

    ts = replace(ts, selected=None, playhead=1.0)
    ts = te.apply_timeline(ts, te.SelectKey(1))
    assert ts.selected == 1 and ts.playhead == 2.0
    ts = te.apply_timeline(ts, te.SelectKey(1))
    assert ts.selected == 0 and ts.playhead == 0.0


def test_onion_skin_shows_the_neighbouring_keys(ts):
    ts = two_keys(ts)
    from dataclasses import replace

    mid = replace(ts, playhead=1.0)
    ghosts = mid.onion_poses()
    assert len(ghosts) == 2
    assert ghosts[1]["joint1"] == pytest.approx(0.5) and ghosts[0]["joint1"] == pytest.approx(0.0)
    assert te.apply_timeline(mid, te.ToggleOnion()).onion_poses() == ()


def test_play_needs_a_motion(ts):
    out = te.apply_timeline(ts, te.TogglePlay())
    assert not out.playback.playing and "two key frames" in out.message
    assert math.isclose(out.playhead, 0.0)
