import math

import numpy as np
import pytest

from robopose.config import parse_urdf
from robopose.errors import ConfigError
from robopose.model import JointKind, forward

ROBOT = """<?xml version="1.0"?>
<robot name="demo">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="cam"/>
  <joint name="mount" type="fixed">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l2"/><child link="tool"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.05"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="l2"/><child link="cam"/>
    <origin xyz="0 0.03 0"/>
  </joint>
</robot>
"""


def test_fixed_joints_merge_and_leaf_links_become_effectors():
    name, tree = parse_urdf(ROBOT, "demo.urdf")
    assert name == "demo"
    assert tree.names == ("spin", "slide")
    assert tree.joint("spin").continuous
    assert tree.joint("slide").kind is JointKind.PRISMATIC
    assert set(tree.effector_names) == {"tool", "cam"}
    points = forward(tree, tree.zero_pose())
    # The mount turns everything by 90° about z and lifts it 0.1 m.
    np.testing.assert_allclose(points["tool"], [0, 0.3, 0.1], atol=1e-12)
    np.testing.assert_allclose(points["cam"], [-0.03, 0.2, 0.1], atol=1e-12)
    moved = forward(tree, tree.pose(spin=math.pi / 2, slide=0.05))
    np.testing.assert_allclose(moved["tool"], [-0.15, 0.2, 0.1], atol=1e-12)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (('type="prismatic"', 'type="planar"'),
         "demo.urdf:13: joint 'slide': unsupported joint type 'planar'"),
        (('<axis xyz="1 0 0"/>', '<axis xyz="1 0 0"/><mimic joint="spin"/>'),
         "demo.urdf:16: joint 'slide' <mimic joint=\"spin\">: joint 'slide' (prismatic) mimics 'spin'"),
        (('<limit lower="0" upper="0.05"/>', ''), "joint 'slide': a prismatic joint needs <limit"),
        (('<child link="tool"/>', '<child link="nope"/>'),
         "joint 'slide' <child link=\"nope\">: unknown link 'nope'"),
        (('<axis xyz="0 0 1"/>', '<axis xyz="0 0"/>'),
         "demo.urdf:11: joint 'spin' <axis xyz=\"0 0\">: xyz must be 3 numbers, got 2"),
        (("</robot>", ""), "demo.urdf:"),
    ],
)
def test_urdf_errors_are_located(edit, message):
    with pytest.raises(ConfigError) as info:
        parse_urdf(ROBOT.replace(*edit), "demo.urdf")
    assert message in str(info.value)
