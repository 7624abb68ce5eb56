import math

import numpy as np
import pytest

from robopose.errors import ModelError, UnknownNameError
from robopose.model import Effector, Joint, JointKind, JointTree


def test_topological_order_puts_parents_first_and_keeps_subtrees_contiguous():
    tree = JointTree(
        [
            Joint("hand", "elbow"),
            Joint("elbow", "shoulder"),
            Joint("shoulder"),
            Joint("head", "shoulder"),
        ]
    )
    assert tree.names == ("shoulder", "elbow", "hand", "head")
    assert list(tree.parent_indices) == [-1, 0, 1, 0]
    assert tree.subtree("shoulder") == ("shoulder", "elbow", "hand", "head")
    assert tree.subtree("elbow") == ("elbow", "hand")
    assert tree.children == ((1, 3), (2,), (), ())
    assert tree.chain("hand") == ("shoulder", "elbow", "hand")
    assert tree.is_ancestor(0, 2) and not tree.is_ancestor(1, 3)


@pytest.mark.parametrize(
    ("joints", "effectors", "message"),
    [
        ([Joint("a"), Joint("a")], [], "duplicate joint name 'a'"),
        ([Joint("a"), Joint("b", "zz")], [], "unknown parent 'zz'; joints: a, b"),
        ([Joint("a", "b"), Joint("b", "a")], [], "cycle: a -> b"),
        ([Joint("a")], [Effector("e", "nope")], "effector 'e': unknown joint 'nope'; joints: a"),
        ([Joint("a")], [Effector("e", "a"), Effector("e", "a")], "duplicate effector name 'e'"),
    ],
)
def test_validation_names_the_offender_and_lists_what_exists(joints, effectors, message):
    with pytest.raises(ModelError, match=message):
        JointTree(joints, effectors)


def test_joint_validation():
    with pytest.raises(ModelError, match="joint 'a': axis is the zero vector"):
        Joint("a", axis=(0, 0, 0))
    with pytest.raises(ModelError, match="lower limit 2 is above upper limit 1"):
        Joint("a", lower=2, upper=1)
    with pytest.raises(ModelError, match="prismatic joint needs finite limits"):
        Joint("a", kind=JointKind.PRISMATIC, lower=-math.inf, upper=1)
    with pytest.raises(ModelError, match="origin xyz must be 3 numbers"):
        Joint("a", origin_xyz=(1, 2))
    assert Joint("a", axis=(0, 0, 2)).axis == (0.0, 0.0, 1.0)
    assert Joint("c", lower=-math.inf, upper=math.inf).continuous
    fixed = Joint("f", kind="fixed", lower=-1, upper=1)
    assert (fixed.lower, fixed.upper, fixed.movable) == (0.0, 0.0, False)


def test_lookups_raise_unknown_name_with_the_known_ones():
    tree = JointTree([Joint("a"), Joint("b", "a")], [Effector("tip", "b")])
    with pytest.raises(UnknownNameError, match="unknown joint 'x'; known: a, b"):
        tree.index("x")
    with pytest.raises(UnknownNameError, match="unknown effector 'x'; known: tip"):
        tree.effector("x")


def test_zero_pose_clips_into_limits_and_pose_by_name():
    tree = JointTree([Joint("a", lower=0.5, upper=1.0), Joint("b", "a")])
    assert tree.zero_pose().as_dict() == {"a": 0.5, "b": 0.0}
    pose = tree.pose(b=0.3)
    assert pose["b"] == 0.3 and pose["a"] == 0.5
    assert tree.within_limits(pose)
    assert not tree.within_limits(pose.replace(a=2.0))
    np.testing.assert_allclose(pose.replace(a=2.0).clip(tree).q, [1.0, 0.3])


def test_replace_joint_renames_children_and_effectors():
    tree = JointTree([Joint("a"), Joint("b", "a")], [Effector("tip", "a")])
    renamed = tree.replace_joint("a", name="base")
    assert renamed.names == ("base", "b")
    assert renamed.joint("b").parent == "base"
    assert renamed.effector("tip").joint == "base"
    assert tree.names == ("a", "b")


def test_reach_bounds_every_effector_distance():
    tree = JointTree(
        [Joint("a", origin_xyz=(0, 0, 0.1)), Joint("p", "a", "prismatic", (1, 0, 0), (0.2, 0, 0),
                                                   lower=0, upper=0.05)],
        [Effector("tip", "p", (0.1, 0, 0))],
    )
    assert tree.reach == pytest.approx(0.1 + 0.2 + 0.05 + 0.1)
