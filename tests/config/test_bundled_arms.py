"""Each bundled arm's forward kinematics equals its public description's.

The descriptions are vendored under tests/data/bundled/ as minimal extracts (joints, links,
origins) of the files named in their headers and in each config's; the xacro ones are
expanded by the same importer users run on the originals."""

from pathlib import Path

import numpy as np
import pytest

from robopose.config import load_arm
from robopose.config.urdf_collision import load_urdf_robot
from robopose.model import JointTree, forward, joint_frames

ROOT = Path(__file__).parent.parent.parent
DATA = ROOT / "tests" / "data" / "bundled"

OMX_JOINTS = {"joint1": "joint1", "joint2": "joint2", "joint3": "joint3", "joint4": "joint4",
              "gripper": "gripper_left_joint", "gripper_sub": "gripper_right_joint"}
OMX_EFFECTORS = {"end_effector": "end_effector_link", "gripper": "gripper_left_link",
                 "gripper_sub": "gripper_right_link"}
PX100_JOINTS = {n: n for n in ("waist", "shoulder", "elbow", "wrist_angle", "gripper",
                               "left_finger", "right_finger")}
PX100_EFFECTORS = {n: f"px100/{n}" for n in ("gripper_prop_link", "left_finger_link",
                                             "right_finger_link", "ee_gripper_link")}
KOCH_JOINTS = {"shoulder_pan": "joint1", "shoulder_lift": "joint2", "elbow_flex": "joint3",
               "wrist_flex": "joint4", "wrist_roll": "joint5", "gripper": "joint_gripper"}

CASES = [
    ("openmanipulator_x.yaml", "open_manipulator_x_arm.urdf.xacro", OMX_JOINTS, OMX_EFFECTORS),
    ("openmanipulator_x_urdf.yaml", "open_manipulator_x_arm.urdf.xacro", OMX_JOINTS,
     OMX_EFFECTORS),
    ("px100.yaml", "px100.urdf.xacro", PX100_JOINTS, PX100_EFFECTORS),
    ("koch_v1_1.yaml", "low_cost_robot.xacro", KOCH_JOINTS, {"gripper": "gripper_moving_1"}),
]


def _poses(tree: JointTree, count: int, seed: int):
    """Named poses and random ones within the bundled tree's limits (followers derived)."""
    rng = np.random.default_rng(seed)
    yield tree.zero_pose().q
    for _ in range(count):
        yield tree.clip(rng.uniform(tree.lower, tree.upper))


@pytest.mark.parametrize(("config", "description", "joints", "effectors"), CASES,
                         ids=[c[0] for c in CASES])
def test_bundled_fk_equals_the_descriptions(config, description, joints, effectors):
    arm = load_arm(ROOT / "configs" / config)
    source = load_urdf_robot(DATA / description).tree
    tree = arm.tree
    assert set(tree.names) == set(joints), "every joint is mapped onto the description"
    for name, theirs in joints.items():
        rule, their_rule = tree.mimic(name), source.mimic(theirs)
        assert (rule is None) == (their_rule is None), name
        if rule is not None:
            assert joints[rule.joint] == their_rule.joint
            assert (rule.multiplier, rule.offset) == (their_rule.multiplier, their_rule.offset)
    poses = [p.q for _, p in arm.poses] + list(_poses(tree, 25, seed=len(config)))
    for q in poses:
        theirs = np.zeros(len(source))
        for name, their_name in joints.items():
            theirs[source.index(their_name)] = q[tree.index(name)]
        ours_frames = joint_frames(tree, q)
        their_frames = joint_frames(source, theirs)
        for name, their_name in joints.items():
            np.testing.assert_allclose(ours_frames[tree.index(name)],
                                       their_frames[source.index(their_name)], atol=1e-9,
                                       err_msg=f"{config}: joint {name}")
        ours_points, their_points = forward(tree, q), forward(source, theirs)
        for name, their_name in effectors.items():
            np.testing.assert_allclose(ours_points[name], their_points[their_name], atol=1e-9,
                                       err_msg=f"{config}: effector {name}")


@pytest.mark.parametrize("config", ["koch_v1_1.yaml", "px100.yaml"])
def test_servo_tables(config):
    arm = load_arm(ROOT / "configs" / config)
    assert arm.bus.protocol == 2 and arm.bus.baudrate == 1_000_000
    table = {s.joint: (s.id, s.model) for s in arm.servos}
    if config == "koch_v1_1.yaml":
        assert table == {
            "shoulder_pan": (1, "XL430-W250"), "shoulder_lift": (2, "XL430-W250"),
            "elbow_flex": (3, "XL330-M288"), "wrist_flex": (4, "XL330-M288"),
            "wrist_roll": (5, "XL330-M288"), "gripper": (6, "XL330-M288")}
    else:
        assert table == {name: (i, "XL430-W250") for i, name in enumerate(
            ("waist", "shoulder", "elbow", "wrist_angle", "gripper"), start=1)}
        assert arm.tree.followers == ("right_finger",)
