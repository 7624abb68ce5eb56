"""Motion with mimic joints: followers are derived, never keyed, and narrow their leaders."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.errors import ModelError
from robopose.model import Arm, Joint, JointTree, Mimic, Pose, ServoSpec
from robopose.motion import Interpolation, Keyframe, PartialPose, Quantity, Timeline, check, retime
from robopose.motion.mimic_limits import Bound, caps, position_limits
from tests.model.mimic_arms import gripper_arm


def geared(follower_cap: float = 2.0, follower_acc: float | None = None) -> Arm:
    """``b`` turns twice as far as ``a`` (+0.1 rad); both have servos with their own caps."""
    tree = JointTree([
        Joint("a", lower=-1.0, upper=1.0),
        Joint("b", "a", origin_xyz=(0.1, 0, 0), lower=-1.5, upper=2.5, mimic=Mimic("a", 2.0, 0.1)),
    ])
    servos = (ServoSpec("a", 1, "XL430-W250", max_velocity=2.0, max_acceleration=20.0),
              ServoSpec("b", 2, "XL430-W250", max_velocity=follower_cap, max_acceleration=follower_acc))
    return Arm("geared", tree, servos)


def test_a_key_that_names_a_follower_is_refused_naming_its_leader():
    tree = gripper_arm()
    with pytest.raises(ModelError, match=r"joint 'right' follows 'left'.*key 'left' instead"):
        PartialPose(tree, {"right": -0.01})
    with pytest.raises(ModelError, match="follows 'left'"):
        Timeline(tree).add_pose(0.0, {"pitch": 0.2, "right": -0.01})
    # given with its leader (a full pose's values), the follower is left out: the leader decides
    assert PartialPose(tree, tree.pose(left=0.01).as_dict()).names == ("yaw", "pitch", "left")
    assert PartialPose(tree, {"left": 0.01, "right": 0.5}).as_dict() == {"left": 0.01}


def test_keying_a_full_pose_keys_the_independent_joints_only():
    tree = gripper_arm()
    pose = tree.pose(pitch=0.2, left=0.01)
    key = PartialPose.from_pose(tree, pose)
    assert key.names == ("yaw", "pitch", "left")
    assert key.is_full(tree)
    # a follower picked for a masked key stands for its leader
    assert PartialPose.from_pose(tree, pose, ("right",)).as_dict() == {"left": 0.01}


def test_samples_always_carry_followers():
    tree = gripper_arm()
    timeline = (Timeline(tree).add_pose(0.0, {"left": 0.0, "pitch": 0.0})
                .add_pose(1.0, {"left": 0.02, "pitch": 1.0}, Interpolation.LINEAR))
    assert timeline.unset_joints == ("yaw",)
    pose = timeline.sample(0.5)
    assert pose["right"] == pytest.approx(-0.01)
    _, q = timeline.sample_uniform(50.0)
    np.testing.assert_array_equal(q[:, tree.index("right")], -q[:, tree.index("left")])
    many = timeline.sample_many([0.25, 0.75, 0.1])
    np.testing.assert_array_equal(many, tree.complete(many))
    keyed = timeline.add_sampled(0.3)
    assert "right" not in keyed.resolved(1).names


@settings(max_examples=40, deadline=None)
@given(values=st.lists(st.tuples(st.floats(-1.0, 1.0), st.floats(0.0, 0.025)), min_size=2, max_size=5),
       probes=st.lists(st.floats(-1.0, 6.0), min_size=1, max_size=20))
def test_every_sample_is_consistent(values, probes):
    tree = gripper_arm()
    timeline = Timeline(tree, [Keyframe(i * 1.0, PartialPose(tree, {"pitch": p, "left": g}))
                               for i, (p, g) in enumerate(values)])
    q = timeline.sample_many(probes)
    np.testing.assert_array_equal(q, tree.complete(q))
    for t in probes:
        one = timeline.sample(t)
        np.testing.assert_array_equal(one.q, tree.complete(one.q))


def test_a_followers_cap_limits_its_leader_by_the_multiplier():
    arm = geared(follower_cap=2.0, follower_acc=10.0)
    velocity, acceleration = caps(arm, "a")
    assert (velocity.value, velocity.via) == (1.0, "b")  # b's 2.0 rad/s over |2|
    assert (acceleration.value, acceleration.via) == (5.0, "b")
    assert caps(arm, "b")[0] == Bound(2.0, None)
    assert caps(geared(follower_cap=8.0), "a")[0].via is None  # a's own 2.0 is tighter than 4.0


def test_preflight_names_leader_and_follower_for_a_followers_cap():
    arm = geared(follower_cap=2.0)
    # a moves at 1.5 rad/s: within its own 2.0, but b moves at 3.0 against its cap 2.0
    timeline = (Timeline(arm.tree).add_pose(0.0, {"a": 0.0})
                .add_pose(0.5, {"a": 0.75}, Interpolation.LINEAR))
    report = check(arm, timeline, rate_hz=200.0)
    velocity = [e for e in report.excesses if e.quantity is Quantity.VELOCITY]
    assert velocity and all(e.joint == "a" and e.via == "b" for e in velocity)
    assert velocity[0].limit == 1.0
    assert "a: velocity" in velocity[0].describe() and "follower b" in velocity[0].describe()
    assert not report.for_joint("b")


def test_preflight_checks_leader_positions_against_follower_limits():
    arm = geared()
    # b = 2a + 0.1 within [-1.5, 2.5] → a within [-0.8, 1.0]
    low, high = position_limits(arm, "a")
    assert (low.value, low.via) == (pytest.approx(-0.8), "b")
    assert high.via is None
    timeline = Timeline(arm.tree).add_pose(0.0, {"a": -0.9}).add_pose(1.0, {"a": 0.0})
    report = check(arm, timeline)
    [excess] = [e for e in report.excesses if e.quantity is Quantity.POSITION]
    assert (excess.joint, excess.via) == ("a", "b")
    assert "below lower limit -0.8" in excess.describe()


def test_retime_fits_the_followers_cap():
    arm = geared(follower_cap=2.0)
    timeline = (Timeline(arm.tree).add_pose(0.0, {"a": 0.0})
                .add_pose(0.5, {"a": 0.75}, Interpolation.LINEAR))
    result = retime(arm, timeline, rate_hz=200.0)
    assert result.report.ok
    _, q = result.timeline.sample_uniform(200.0)
    assert np.max(np.abs(np.diff(q[:, 1]))) * 200.0 <= 2.0 * 1.0001


def test_the_pose_a_timeline_samples_keeps_followers_on_replace():
    tree = gripper_arm()
    pose = Timeline(tree).add_pose(0.0, {"left": 0.01}).sample(0.0)
    assert isinstance(pose, Pose)
    assert pose.replace(left=0.02)["right"] == pytest.approx(-0.02)
