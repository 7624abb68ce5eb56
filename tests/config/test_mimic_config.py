"""Mimic joints in arm configs (``mimic:`` on a joint) and in URDF (``<mimic>``)."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from robopose.config import load_arm, parse_arm, save_arm
from robopose.config.animation_file import load_animation
from robopose.config.source import Document
from robopose.config.urdf import parse_urdf
from robopose.errors import ConfigError
from robopose.model import Mimic, forward

ARM = """\
version: 1
joints:
  - {name: wrist, type: revolute, axis: [0, 0, 1], limits: [-2, 2]}
  - {name: left, parent: wrist, type: prismatic, axis: [0, 1, 0], xyz: [0.1, 0, 0], limits: [0, 0.03]}
  - name: right
    parent: wrist
    type: prismatic
    axis: [0, 1, 0]
    xyz: [0.1, 0, 0]
    limits: [-0.02, 0]
    mimic: {joint: left, multiplier: -1, offset: 0.0}
effectors:
  - {name: left_tip, joint: left}
  - {name: right_tip, joint: right}
"""


def parse(text: str):
    return parse_arm(Document(textwrap.dedent(text), "arm.yaml"))


def test_yaml_mimic_loads_and_narrows_the_leader():
    tree = parse(ARM).tree
    assert tree.joint("right").mimic == Mimic("left", -1.0, 0.0)
    assert tree.followers == ("right",)
    assert tree.limits("left") == (0.0, 0.02)
    points = forward(tree, tree.pose(left=0.015))
    np.testing.assert_allclose(points["right_tip"], [0.1, -0.015, 0.0], atol=1e-15)


def test_yaml_mimic_defaults():
    tree = parse(ARM.replace("{joint: left, multiplier: -1, offset: 0.0}", "{joint: left}")
                 .replace("limits: [-0.02, 0]", "limits: [0, 0.02]")).tree
    assert tree.joint("right").mimic == Mimic("left")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("joint: left, multiplier", "joint: nope, multiplier"),
         "arm.yaml:11: joints[2].mimic: joint 'right': mimics unknown joint 'nope'"),
        (("multiplier: -1", "multiplier: 0"), "arm.yaml:11: joints[2].mimic.multiplier: "),
        (("multiplier: -1", "multiplier: .nan"), "arm.yaml:11: joints[2].mimic.multiplier: "),
        (("offset: 0.0", "offset: 0.0, gain: 2"), "arm.yaml:11: joints[2].mimic.gain: unknown key"),
        (("{joint: left, multiplier: -1, offset: 0.0}", "{multiplier: -1}"),
         "arm.yaml:11: joints[2].mimic: missing key 'joint'"),
        (("offset: 0.0", "offset: 0.5"),
         "arm.yaml:11: joints[2].mimic: joint 'right' [-0.02, 0] mimics 'left' [0, 0.03]"),
        (("type: prismatic\n    axis", "type: revolute\n    axis"),
         "joint 'right' (revolute) mimics 'left' (prismatic)"),
    ],
)
def test_yaml_mimic_errors_are_located(edit, message):
    with pytest.raises(ConfigError) as info:
        parse(ARM.replace(*edit))
    assert message in str(info.value)


def test_a_follower_servo_narrows_its_leader_and_errors_name_both():
    servos = """\
servos:
  left: {id: 1, model: XL430-W250}
  right: {id: 2, model: XL430-W250, limits: [-0.01, 0]}
"""
    arm = parse(ARM.replace("limits: [-0.02, 0]", "limits: [-0.05, 0]") + servos)
    lo, hi = arm.tree.limits("left")
    assert lo == 0.0 and hi == pytest.approx(0.01)


def test_save_writes_mimic_back(tmp_path):
    arm = parse(ARM)
    path = tmp_path / "arm.yaml"
    save_arm(arm, path)
    assert "mimic:" in path.read_text()
    again = load_arm(path)
    assert again.tree == arm.tree
    assert again.tree.joint("right").mimic == Mimic("left", -1.0, 0.0)


URDF = """\
<?xml version="1.0"?>
<robot name="grip">
  <link name="base"/>
  <link name="palm"/>
  <link name="finger_l"/>
  <link name="finger_r"/>
  <joint name="wrist" type="revolute">
    <parent link="base"/><child link="palm"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2"/>
  </joint>
  <joint name="left" type="prismatic">
    <parent link="palm"/><child link="finger_l"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-0.01" upper="0.02"/>
  </joint>
  <joint name="right" type="prismatic">
    <parent link="palm"/><child link="finger_r"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-0.03" upper="0.03"/>
    <mimic joint="left" multiplier="-1" offset="0.001"/>
  </joint>
</robot>
"""


def test_urdf_mimic_is_read():
    _, tree = parse_urdf(URDF, "grip.urdf")
    assert tree.joint("right").mimic == Mimic("left", -1.0, 0.001)
    pose = tree.pose(left=0.02)
    assert pose["right"] == pytest.approx(-0.019)
    np.testing.assert_allclose(forward(tree, pose)["finger_r"], [0.1, -0.019, 0.0], atol=1e-15)


def test_urdf_mimic_defaults_to_one_and_zero():
    _, tree = parse_urdf(URDF.replace(' multiplier="-1" offset="0.001"', ""), "grip.urdf")
    assert tree.joint("right").mimic == Mimic("left")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (('multiplier="-1"', 'multiplier="abc"'),
         "grip.urdf:18: joint 'right' <mimic multiplier=\"abc\">: multiplier must be a number"),
        (('multiplier="-1"', 'multiplier="0"'),
         "grip.urdf:18: joint 'right' <mimic multiplier=\"0\">: multiplier must not be 0"),
        (('offset="0.001"', 'offset="inf"'),
         "grip.urdf:18: joint 'right' <mimic offset=\"inf\">: offset must be a finite number"),
        (('joint="left" ', ''), "grip.urdf:18: joint 'right' <mimic>: <mimic> needs the attribute 'joint'"),
        (('joint="left" ', 'joint="thumb" '),
         "grip.urdf:18: joint 'right' <mimic joint=\"thumb\">: joint 'right': mimics unknown joint 'thumb'"),
        (('joint="left" ', 'joint="wrist" '),
         "grip.urdf:18: joint 'right' <mimic joint=\"wrist\">: joint 'right' (prismatic) mimics 'wrist'"),
    ],
)
def test_urdf_mimic_errors_point_at_the_mimic_element(edit, message):
    with pytest.raises(ConfigError) as info:
        parse_urdf(URDF.replace(*edit), "grip.urdf")
    assert message in str(info.value)


def test_an_animation_key_that_names_a_follower_is_refused_at_its_line(tmp_path):
    (tmp_path / "arm.yaml").write_text(ARM)
    (tmp_path / "anim.yaml").write_text(textwrap.dedent("""\
        version: 1
        arm: arm.yaml
        keyframes:
          - {time: 0, pose: {wrist: 0, left: 0}}
          - time: 1
            pose: {wrist: 1, right: -0.01}
        """))
    with pytest.raises(ConfigError) as info:
        load_animation(tmp_path / "anim.yaml")
    assert str(info.value) == (f"{tmp_path / 'anim.yaml'}:6: keyframes[1].pose.right: joint 'right' "
                               "follows 'left' (a mimic joint) and cannot be keyed; key 'left' instead")
