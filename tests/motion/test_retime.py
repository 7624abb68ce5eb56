import pytest
from hypothesis import given, settings

from robopose.motion import Interpolation, Keyframe, PartialPose, Quantity, Timeline, check, retime
from robopose.motion.retime import segments_for
from tests.motion.support import TREE, capped_arm, timelines

It = Interpolation
ARM = capped_arm(velocity=2.0, acceleration=8.0)
RATE = 50.0  # a coarse grid keeps the property tests quick; the logic does not depend on it


@settings(max_examples=40)
@given(timelines(interpolations=(It.SMOOTH, It.EASE, It.LINEAR), min_gap=0.05))
def test_retime_fixes_every_excess_and_changes_nothing_else(tl):
    before = check(ARM, tl, RATE)
    offending = set()
    for excess in before.excesses:
        offending |= segments_for(tl, excess, 1.0 / RATE)
    result = retime(ARM, tl, RATE)
    assert result.ok, result.report.format()
    stretched = {s.segment for s in result.stretched}
    assert offending <= stretched  # every reported excess was worked on
    new = result.timeline
    assert len(new) == len(tl) and new.keys[0].time == tl.keys[0].time
    for i, (a, b) in enumerate(zip(tl.keys, new.keys)):
        assert (a.pose, a.interpolation, a.hold) == (b.pose, b.interpolation, b.hold), i
    for i, (old, now) in enumerate(zip(tl.segment_durations, new.segment_durations)):
        if i in stretched:
            assert now > old
        else:
            assert now == pytest.approx(old, abs=1e-9)
    if before.ok:
        assert new == tl and not result.stretched


def test_only_the_fast_segment_is_stretched():
    zero = PartialPose(TREE, TREE.zero_pose().as_dict())
    tl = Timeline(TREE, [Keyframe(0.0, zero, It.EASE),
                         Keyframe(2.0, PartialPose(TREE, {"elbow": 0.5}), It.EASE),
                         Keyframe(2.5, PartialPose(TREE, {"elbow": 2.0}), It.EASE),
                         Keyframe(4.5, PartialPose(TREE, {"elbow": 2.2}), It.EASE)])
    report = check(ARM, tl, RATE)
    assert {e.quantity for e in report.excesses} == {Quantity.VELOCITY, Quantity.ACCELERATION}
    result = retime(ARM, tl, RATE)
    assert result.ok and [s.segment for s in result.stretched] == [1]
    # eased 1.5 rad: peak velocity 2.25/T ≤ 2 and 9/T² ≤ 8 need T ≥ 1.125 s
    assert 1.125 <= result.stretched[0].new <= 1.2
    assert result.timeline.segment_durations[0] == 2.0
    assert result.timeline.segment_durations[2] == pytest.approx(2.0)


def test_what_time_cannot_fix_is_left_in_the_report():
    zero = PartialPose(TREE, TREE.zero_pose().as_dict())
    tl = Timeline(TREE, [Keyframe(0.0, zero, It.STEP), Keyframe(1.0, PartialPose(TREE, {"elbow": 1.0}))])
    result = retime(ARM, tl, RATE)
    assert not result.ok and not result.stretched and result.timeline == tl
    assert {e.quantity for e in result.report.excesses} == {Quantity.VELOCITY, Quantity.ACCELERATION}
