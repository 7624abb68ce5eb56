"""Arm structure edits: poses, servos and mirror pairs follow every change."""

import pytest

from robopose.errors import ModelError
from robopose.model import Arm, JointKind, MirrorPair, ServoSpec
from robopose.ui.editor import structure


def servoed(tree):
    servos = tuple(ServoSpec(n, k + 1, "XL430-W250") for k, n in enumerate(tree.names))
    return Arm("a", tree, servos=servos, mirror=(MirrorPair("j2", "j3", -1),),
               poses=(("p", tree.pose(j1=0.1, j2=0.2, j3=0.3)),))


def test_remap_pose_keeps_names_and_zeroes_new_joints(planar):
    arm, name = structure.add_child(Arm("a", planar), "j3")
    pose = structure.remap_pose(planar.pose(j2=0.4), arm.tree)
    assert pose.names == arm.tree.names and pose["j2"] == 0.4 and pose[name] == 0.0


def test_add_child_defaults(planar):
    arm, name = structure.add_child(Arm("a", planar), "j2")
    joint = arm.tree.joint(name)
    assert name == "j2_child" and joint.parent == "j2" and joint.axis == (0.0, 0.0, 1.0)
    assert joint.origin_xyz[0] > 0
    _, second = structure.add_child(arm, "j2")
    assert second == "j2_child_2"


def test_remove_drops_servos_mirror_and_effectors(planar):
    arm = servoed(planar)
    out, removed = structure.remove_joint(arm, "j3")
    assert removed == ("j3",)
    assert [s.joint for s in out.servos] == ["j1", "j2"]
    assert out.mirror == () and out.tree.effectors == ()
    assert dict(out.poses)["p"].names == ("j1", "j2")
    with pytest.raises(ModelError, match="last joints"):
        structure.remove_joint(arm, "j1")


def test_rename_carries_over(planar):
    arm = structure.rename_joint(servoed(planar), "j2", "elbow")
    assert arm.servo("elbow").id == 2
    assert arm.mirror[0].left == "elbow"
    assert dict(arm.poses)["p"]["elbow"] == pytest.approx(0.2)
    with pytest.raises(ModelError, match="already exists"):
        structure.rename_joint(arm, "elbow", "j3")


def test_set_kind_gives_suitable_limits(planar):
    arm = structure.set_kind(Arm("a", planar), "j2", JointKind.PRISMATIC)
    j = arm.tree.joint("j2")
    assert j.kind is JointKind.PRISMATIC and (j.lower, j.upper) == structure.DEFAULT_PRISMATIC_TRAVEL
    arm = structure.set_kind(arm, "j2", JointKind.FIXED)
    assert not arm.tree.joint("j2").movable


def test_set_limits_checks_order(planar):
    with pytest.raises(ModelError, match="above upper"):
        structure.set_limits(Arm("a", planar), "j1", 1.0, -1.0)


def test_place_effector_adds_and_moves(planar):
    arm = structure.place_effector(Arm("a", planar), "mid", "j2", (0.05, 0, 0))
    assert arm.tree.effector_names == ("tip", "mid")
    arm = structure.place_effector(arm, "tip", "j1", (0.01, 0, 0))
    assert arm.tree.effector_names == ("tip", "mid") and arm.tree.effector("tip").joint == "j1"


def test_unique_name():
    assert structure.unique_name("a", {"b"}) == "a"
    assert structure.unique_name("a", {"a", "a_2"}) == "a_3"


def test_a_joint_made_fixed_loses_its_servo_and_mirror_pairs(planar):
    arm = structure.set_kind(servoed(planar), "j2", JointKind.FIXED)
    assert arm.servo("j2") is None and arm.servo("j1") is not None
    assert arm.mirror == ()
