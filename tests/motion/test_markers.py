"""Markers: the type refuses what a file could not hold, an animation keeps them in time order
through its edits, and a retime moves them with the stretched motion."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.errors import ModelError
from robopose.motion import Animation, Interpolation, Keyframe, Marker, PartialPose, Timeline, retime
from robopose.motion.retime_markers import moved_time
from tests.motion.support import TREE, capped_arm, timelines

It = Interpolation


def fast() -> Timeline:
    """Four eased keys; the move from 2.0 s to 2.5 s is too fast for the caps."""
    zero = PartialPose(TREE, TREE.zero_pose().as_dict())
    return Timeline(TREE, [Keyframe(0.0, zero, It.EASE),
                           Keyframe(2.0, PartialPose(TREE, {"elbow": 0.5}), It.EASE, hold=0.4),
                           Keyframe(2.9, PartialPose(TREE, {"elbow": 2.0}), It.EASE),
                           Keyframe(4.9, PartialPose(TREE, {"elbow": 2.2}), It.EASE)])


@pytest.mark.parametrize(("time", "name", "message"), [
    (1.0, "", "a marker needs a name"),
    (1.0, "   ", "a marker needs a name"),
    (1.0, None, "a marker needs a name"),
    (-0.5, "a", "marker 'a': its time must be ≥ 0 s, got -0.5 s"),
    (math.nan, "a", "marker 'a': its time must be a finite number of seconds"),
    (math.inf, "a", "marker 'a': its time must be a finite number of seconds"),
    ("soon", "a", "marker 'a': its time must be a number of seconds, got 'soon'"),
    (True, "a", "marker 'a': its time must be a number of seconds, got True"),
    (2e7, "a", "marker 'a': its time must be at most 1e+07 s"),
])
def test_a_marker_refuses_a_bad_name_or_time(time, name, message):
    with pytest.raises(ModelError, match=message.replace("(", r"\(").replace("+", r"\+")):
        Marker(time, name)


def test_a_marker_time_is_a_float():
    assert Marker(2, "beat").time == 2.0 and isinstance(Marker(2, "beat").time, float)


def test_an_animation_holds_its_markers_in_time_order_with_unique_names():
    tl = fast()
    animation = Animation("arm.yaml", tl, markers=[Marker(3.0, "b"), Marker(1.0, "c"),
                                                   Marker(1.0, "a")])
    assert [m.name for m in animation.markers] == ["a", "c", "b"]
    assert isinstance(animation.markers, tuple)
    with pytest.raises(ModelError, match="two markers are named 'a'; marker names are unique"):
        animation.with_markers([Marker(1.0, "a"), Marker(2.0, "a")])
    with pytest.raises(ModelError, match="expected a Marker"):
        Animation("arm.yaml", tl, markers=[(1.0, "a")])


def test_markers_are_part_of_the_animation_and_survive_its_edits():
    animation = Animation("arm.yaml", fast())
    marked = animation.with_markers([Marker(2.0, "beat")])
    assert marked != animation and marked.with_markers([]) == animation
    moved = marked.with_timeline(marked.timeline.move(3, 6.0))
    assert moved.markers == marked.markers  # a key dragged in time leaves the markers
    assert marked.with_loop(marked.loop).markers == marked.markers
    assert marked.sample(1.0) == animation.sample(1.0)  # markers do not change the motion


def test_a_retime_moves_each_marker_with_the_stretched_motion():
    arm = capped_arm(velocity=2.0, acceleration=8.0)
    tl = fast()
    marks = [Marker(0.5, "early"), Marker(2.0, "on_key"), Marker(2.2, "in_hold"),
             Marker(2.65, "mid"), Marker(2.9, "on_next"), Marker(6.0, "after")]
    animation = Animation("arm.yaml", tl, markers=marks)
    result = retime(arm, animation, 50.0)
    assert [s.segment for s in result.stretched] == [1]
    fixed = result.applied_to(animation)
    new = result.timeline
    assert fixed.timeline == new
    at = {m.name: m.time for m in fixed.markers}
    assert at["early"] == 0.5 and at["on_key"] == new[1].time and at["in_hold"] == pytest.approx(2.2)
    assert at["on_next"] == new[2].time  # a marker on a key stays on it
    assert at["mid"] == pytest.approx((new[1].departure + new[2].time) / 2)
    assert at["after"] == pytest.approx(6.0 + new[-1].time - tl[-1].time)


@settings(max_examples=40, deadline=None)
@given(timelines(), st.data())
def test_moved_time_keeps_keys_on_keys_and_order(tl, data):
    durations = [d * data.draw(st.floats(1.0, 4.0)) for d in tl.segment_durations]
    stretched = tl.with_segment_durations(durations)
    for old, new in zip(tl.keys, stretched.keys):
        assert moved_time(tl, stretched, old.time) == new.time
        assert moved_time(tl, stretched, old.departure) == new.departure
    times = sorted(data.draw(st.lists(st.floats(0.0, tl.duration + 5.0), max_size=8)))
    moved = [moved_time(tl, stretched, t) for t in times]
    assert moved == sorted(moved) and all(t >= 0.0 for t in moved)


def test_moved_time_leaves_a_time_alone_when_the_keys_differ():
    tl = fast()
    assert moved_time(tl, Timeline(TREE), 1.5) == 1.5
