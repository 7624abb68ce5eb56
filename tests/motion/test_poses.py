import pytest

from robopose.errors import ModelError, UnknownNameError
from robopose.motion import PartialPose, PoseLibrary
from tests.motion.support import TREE


def test_partial_pose_keeps_tree_order_and_compares_by_value():
    a = PartialPose(TREE, {"wrist": 0.1, "shoulder": 0.2})
    b = PartialPose(TREE, {"shoulder": 0.2, "wrist": 0.1})
    assert a.names == ("shoulder", "wrist") and a == b and hash(a) == hash(b)
    assert not a.is_full(TREE)
    assert PartialPose.from_pose(TREE, TREE.zero_pose()).is_full(TREE)


def test_partial_pose_over_a_base_sets_only_its_joints():
    base = TREE.pose(elbow=0.5)
    pose = PartialPose(TREE, {"shoulder": 1.0}).over(base)
    assert pose["shoulder"] == 1.0 and pose["elbow"] == 0.5


def test_unknown_joint_lists_the_tree_joints():
    with pytest.raises(UnknownNameError, match=r"knee.*shoulder, elbow, lift, wrist"):
        PartialPose(TREE, {"knee": 0.0})
    with pytest.raises(ModelError, match="finite"):
        PartialPose(TREE, {"elbow": float("nan")})


def test_library_edits_return_new_libraries_in_order():
    lib = PoseLibrary(TREE, {"a": {"elbow": 0.1}, "b": TREE.zero_pose()})
    lib2 = lib.with_pose("c", {"wrist": 0.3}).renamed("a", "z").without("b")
    assert list(lib) == ["a", "b"]
    assert list(lib2) == ["z", "c"] and lib2["z"] == lib["a"]
    with pytest.raises(UnknownNameError, match="pose 'q'; known: a, b"):
        lib["q"]
    with pytest.raises(ModelError, match="exists already"):
        lib.renamed("a", "b")
