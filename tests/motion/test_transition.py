import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.errors import LimitError, ModelError
from robopose.model import Arm
from robopose.motion import (
    Animation,
    Keyframe,
    PartialPose,
    Profile,
    Timeline,
    plan_soft_start,
    plan_soft_stop,
    plan_transition,
)
from tests.motion.support import TREE, capped_arm, partial_poses

ARM = capped_arm(velocity=2.0, acceleration=8.0)


def peaks(transition, rate=2000.0):
    t, q = transition.sample_uniform(rate)
    v = np.diff(q, axis=0) / np.diff(t)[:, None]
    a = np.diff(v, axis=0) * rate
    return np.abs(v).max(axis=0), np.abs(a).max(axis=0), q


@given(partial_poses(full=True), partial_poses(full=True), st.sampled_from(list(Profile)),
       st.sampled_from([1.0, 0.5]))
def test_transitions_stay_within_the_caps_and_arrive(a, b, profile, fraction):
    start, goal = a.over(TREE.zero_pose()), b.over(TREE.zero_pose())
    tr = plan_transition(ARM, start, goal, profile=profile, speed_fraction=fraction)
    assert tr.sample(0.0) == start and tr.sample(tr.duration) == goal
    if tr.duration < 0.05:  # too short to difference on the test grid
        return
    v, acc, q = peaks(tr)
    caps_v = np.array([s.velocity_cap for s in ARM.servos]) * fraction
    caps_a = np.array([s.max_acceleration for s in ARM.servos]) * fraction
    assert np.all(v <= caps_v * 1.01) and np.all(acc <= caps_a * 1.05)
    # the binding joint uses its cap: the duration is the shortest that fits
    assert np.any((v >= caps_v * 0.97) | (acc >= caps_a * 0.9))
    lo, hi = np.minimum(start.q, goal.q), np.maximum(start.q, goal.q)
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)


def test_minimum_jerk_duration_from_the_caps():
    start = TREE.zero_pose()
    goal = start.replace(elbow=1.0)
    tr = plan_transition(ARM, start, goal)
    # velocity: 1.875·1/2 = 0.94 s; acceleration: sqrt(5.77·1/8) = 0.85 s
    assert tr.duration == pytest.approx(0.9375)
    assert plan_transition(ARM, start, goal, min_duration=3.0).duration == 3.0
    assert plan_transition(ARM, start, start).duration == 0.0


def test_trapezoid_ramps_and_cruises():
    start = TREE.zero_pose()
    tr = plan_transition(ARM, start, start.replace(elbow=2.0), profile=Profile.TRAPEZOIDAL)
    # cruise at 2 rad/s after a 0.25 s ramp at 8 rad/s²: 0.25 + 1.0 s
    assert tr.ramp == pytest.approx(0.25) and tr.duration == pytest.approx(1.25)
    assert tr.sample(tr.duration / 2)["elbow"] == pytest.approx(1.0)


def test_goal_must_be_within_limits_and_start_may_not_be():
    outside = TREE.zero_pose().replace(elbow=2.45)
    with pytest.raises(LimitError, match="elbow"):
        plan_transition(ARM, TREE.zero_pose(), outside.replace(elbow=3.0))
    assert plan_transition(ARM, outside.replace(elbow=3.0), TREE.zero_pose()).duration > 0
    with pytest.raises(ModelError, match="speed_fraction"):
        plan_transition(ARM, outside, outside, speed_fraction=0.0)


def test_soft_start_and_stop():
    arm = Arm(ARM.name, TREE, ARM.servos, poses=(("rest", TREE.pose(elbow=-1.0)),))
    first = PartialPose(TREE, TREE.pose(elbow=0.5).as_dict())
    anim = Animation("a.yaml", Timeline(TREE, [Keyframe(0.0, first), Keyframe(1.0, first)]))
    here = TREE.pose(shoulder=0.3)
    assert plan_soft_start(arm, here, anim).goal == anim.first_pose
    assert plan_soft_stop(arm, here).goal == TREE.pose(elbow=-1.0)
    assert plan_soft_stop(arm, here, rest=here).duration == 0.0
