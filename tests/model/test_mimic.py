"""Mimic joints in the model: validation, derived values, narrowed limits, consistent poses."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from robopose import Effector, Joint, JointKind, JointTree, Mimic, ModelError, Pose

P = JointKind.PRISMATIC


def gripper(multiplier: float = -1.0, offset: float = 0.0, lower2: float = -0.02,
            upper2: float = 0.0) -> JointTree:
    """A wrist with two fingers; ``right`` mimics ``left``."""
    return JointTree(
        [
            Joint("wrist", lower=-2.0, upper=2.0),
            Joint("left", parent="wrist", kind=P, axis=(0, 1, 0), lower=0.0, upper=0.03),
            Joint("right", parent="wrist", kind=P, axis=(0, 1, 0), lower=lower2, upper=upper2,
                  mimic=Mimic("left", multiplier, offset)),
        ],
        [Effector("left_tip", "left", (0.1, 0, 0)), Effector("right_tip", "right", (0.1, 0, 0))],
    )


def test_mimic_defaults_and_rule():
    rule = Mimic("a")
    assert (rule.multiplier, rule.offset) == (1.0, 0.0)
    rule = Mimic("a", 2.0, 0.5)
    assert rule.value(1.5) == 3.5
    assert rule.leader(3.5) == 1.5
    assert Mimic("a", 2.0, 1.0).then(Mimic("b", 3.0, 0.5)) == Mimic("a", 6.0, 3.5)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"multiplier": 0.0}, "multiplier must not be 0"),
        ({"multiplier": math.inf}, "multiplier must be finite"),
        ({"offset": math.nan}, "offset must be finite"),
        ({"offset": "x"}, "offset must be a number"),
        ({"multiplier": True}, "multiplier must be a number"),
    ],
)
def test_mimic_refuses_bad_numbers(kwargs, message):
    with pytest.raises(ModelError, match=message):
        Mimic("a", **kwargs)


def test_followers_independent_and_leaders():
    tree = gripper()
    assert tree.followers == ("right",)
    assert tree.independent == ("wrist", "left")
    assert tree.leader_of("right") == "left"
    assert tree.leader_of("left") is None
    assert tree.mimic("right") == Mimic("left", -1.0, 0.0)
    assert tree.leader_value("right", -0.01) == pytest.approx(0.01)
    with pytest.raises(ModelError, match="'left' is not a follower"):
        tree.leader_value("left", 0.0)


@pytest.mark.parametrize(
    ("joints", "message"),
    [
        ([Joint("a"), Joint("b", parent="a", mimic=Mimic("zz"))],
         "joint 'b': mimics unknown joint 'zz'; joints: a, b"),
        ([Joint("a", kind=JointKind.FIXED), Joint("b", parent="a", mimic=Mimic("a"))],
         "joint 'b': mimics fixed joint 'a'"),
        ([Joint("a"), Joint("b", parent="a", kind=P, lower=0, upper=1, mimic=Mimic("a"))],
         r"joint 'b' \(prismatic\) mimics 'a' \(revolute\)"),
        ([Joint("a"), Joint("b", parent="a", mimic=Mimic("c")), Joint("c", parent="a", mimic=Mimic("b"))],
         "mimic joints form a cycle: b -> c -> b"),
    ],
)
def test_tree_validation_names_the_follower(joints, message):
    with pytest.raises(ModelError, match=message) as caught:
        JointTree(joints)
    assert caught.value.subject == "b"


def test_joint_refuses_mimicking_itself_and_a_fixed_follower():
    with pytest.raises(ModelError, match="'a': mimics itself"):
        Joint("a", mimic=Mimic("a"))
    with pytest.raises(ModelError, match="a fixed joint cannot mimic"):
        Joint("b", kind=JointKind.FIXED, mimic=Mimic("a"))


def test_chains_resolve_to_the_independent_joint():
    tree = JointTree([
        Joint("a", lower=-3, upper=3),
        Joint("b", parent="a", lower=-10, upper=10, mimic=Mimic("a", 2.0, 0.1)),
        Joint("c", parent="b", lower=-10, upper=10, mimic=Mimic("b", -3.0, 0.2)),
    ])
    assert tree.followers == ("b", "c")
    assert tree.leader_of("c") == "a"
    rule = tree.mimic("c")
    assert rule is not None and rule.joint == "a"
    assert (rule.multiplier, rule.offset) == pytest.approx((-6.0, -0.1))
    pose = tree.pose(a=0.5)
    assert pose["b"] == pytest.approx(1.1)
    assert pose["c"] == pytest.approx(-3.1)


def test_complete_fills_followers_from_leaders():
    tree = gripper(multiplier=-0.5, offset=0.001, lower2=-0.1, upper2=0.1)
    q = tree.complete(np.array([0.3, 0.02, 123.0]))
    assert q.tolist() == [0.3, 0.02, -0.5 * 0.02 + 0.001]


def test_limits_are_narrowed_through_the_rule():
    # right = -1 × left, right in [-0.02, 0] → left in [0, 0.02] (own: [0, 0.03])
    tree = gripper()
    assert tree.limits("left") == (0.0, 0.02)
    assert tree.joint("left").upper == 0.03  # the joint keeps what the user wrote
    assert tree.limits("right") == (-0.02, 0.0)
    # multiplier 2, offset 0.01: right in [-0.05, 0.03] → left in [-0.03, 0.01] ∩ [0, 0.03]
    tree = gripper(multiplier=2.0, offset=0.01, lower2=-0.05, upper2=0.03)
    lo, hi = tree.limits("left")
    assert lo == 0.0 and hi == pytest.approx(0.01)


def test_empty_intersection_names_both_joints():
    with pytest.raises(ModelError, match=r"'right'.*mimics 'left'.*no value of 'left'") as caught:
        gripper(multiplier=1.0, offset=0.05, lower2=-0.02, upper2=0.0)
    assert caught.value.subject == "right"


def test_every_pose_the_tree_makes_is_consistent():
    tree = gripper()
    assert tree.zero_pose()["right"] == 0.0
    assert tree.pose(left=0.01)["right"] == pytest.approx(-0.01)
    # a follower given alone moves its leader; with its leader given, the leader stands
    assert tree.pose(right=-0.015)["left"] == pytest.approx(0.015)
    assert tree.pose(left=0.01, right=-0.002)["right"] == pytest.approx(-0.01)
    pose = tree.pose(left=0.01).replace(left=0.005)
    assert pose["right"] == pytest.approx(-0.005)
    assert pose.with_q([0.0, 0.002, 0.7])["right"] == pytest.approx(-0.002)
    clipped = Pose(tree.names, [0.0, 0.03, 0.0]).clip(tree)
    assert clipped["left"] == 0.02 and clipped["right"] == -0.02
    assert tree.within_limits(clipped, tol=0.0)
    raw = Pose(tree.names, [0.0, 0.01, 5.0])  # made without the tree
    assert tree.check_pose(raw).tolist() == [0.0, 0.01, -0.01]
    assert tree.check_pose(np.array([0.0, 0.01, 5.0])).tolist() == [0.0, 0.01, -0.01]


def test_move_joint_drags_a_follower_through_its_leader():
    tree = gripper()
    moved = tree.move_joint(tree.zero_pose(), "right", -0.012)
    assert moved["left"] == pytest.approx(0.012) and moved["right"] == pytest.approx(-0.012)
    beyond = tree.move_joint(tree.zero_pose(), "right", -1.0)
    assert beyond["left"] == 0.02 and beyond["right"] == -0.02
    assert tree.move_joint(tree.zero_pose(), "wrist", 0.5)["wrist"] == 0.5


def test_rename_of_a_leader_renames_the_followers_rule():
    tree = gripper().replace_joint("left", name="finger")
    assert tree.leader_of("right") == "finger"


def test_pose_equality_ignores_the_tree_and_pickles():
    tree = gripper()
    made = tree.pose(left=0.01)
    raw = Pose(tree.names, made.q)
    assert made == raw and hash(made) == hash(raw)
    back = pickle.loads(pickle.dumps(made))
    assert back == made and back.replace(left=0.0)["right"] == 0.0


@pytest.mark.parametrize("multiplier", [1.0, -1.0, 0.3, -7.0, 1.0 / 3.0])
def test_bounds_land_inside_the_follower_limits_exactly(multiplier):
    tree = JointTree([
        Joint("a", lower=-3.0, upper=3.0),
        Joint("b", parent="a", lower=-0.7, upper=0.9, mimic=Mimic("a", multiplier, 0.1)),
    ])
    for value in tree.limits("a"):
        b = tree.pose(a=value)["b"]
        assert -0.7 <= b <= 0.9
