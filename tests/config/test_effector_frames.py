"""Effector frames (``axis`` and ``rpy``) in arm configs and from URDF links."""

import math

import numpy as np
import pytest

from robopose.config import dump_arm, load_arm, parse_urdf
from robopose.errors import ConfigError
from robopose.model.transforms import rpy_matrix

CONFIG = """version: 1
name: framed
joints:
  - {name: base, axis: [0, 0, 1], limits: [-2, 2]}
  - {name: wrist, parent: base, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-2, 2]}
effectors:
  - {name: tool, joint: wrist, point: [0.1, 0, 0], axis: [2, 0, 0]}
  - {name: camera, joint: wrist, point: [0, 0, 0.02], rpy: [0, 1.5, 0]}
  - {name: plain, joint: base}
"""


def test_a_config_gives_axis_and_rpy_and_saves_them_again(tmp_path):
    path = tmp_path / "framed.yaml"
    path.write_text(CONFIG)
    tree = load_arm(path).tree
    tool, camera, plain = tree.effectors
    assert tool.axis == (1.0, 0.0, 0.0)  # normalised
    assert tool.direction == (1.0, 0.0, 0.0)
    assert camera.axis is None and camera.rpy == (0.0, 1.5, 0.0)
    # without an axis, direction targets point the frame's z axis
    assert camera.direction == pytest.approx((math.sin(1.5), 0.0, math.cos(1.5)))
    assert not plain.has_frame and plain.direction == (0.0, 0.0, 1.0)
    again = tmp_path / "again.yaml"
    again.write_text(dump_arm(load_arm(path)))
    assert load_arm(again).tree.effectors == tree.effectors


@pytest.mark.parametrize(("entry", "words"), [
    ("axis: [0, 0, 0]", "axis must not be zero"),
    ("axis: [1, 0]", "axis"),
    ("rpy: [0, 0, .nan]", "rpy"),
])
def test_a_bad_frame_names_its_line(tmp_path, entry, words):
    path = tmp_path / "bad.yaml"
    path.write_text(CONFIG.replace("point: [0.1, 0, 0], axis: [2, 0, 0]", f"point: [0.1, 0, 0], {entry}"))
    with pytest.raises(ConfigError) as info:
        load_arm(path)
    assert info.value.line == 7
    assert words in str(info.value)


URDF = """<?xml version="1.0"?>
<robot name="gripper">
  <link name="base"/><link name="l1"/><link name="tcp"/><link name="flat"/>
  <joint name="spin" type="revolute">
    <parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1"/>
  </joint>
  <joint name="tcp_mount" type="fixed">
    <parent link="l1"/><child link="tcp"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="flat_mount" type="fixed">
    <parent link="l1"/><child link="flat"/>
    <origin xyz="0 0.1 0"/>
  </joint>
</robot>
"""


def test_a_urdf_link_reached_through_a_turned_fixed_joint_carries_its_frame():
    _, tree = parse_urdf(URDF, "gripper.urdf")
    tcp, flat = tree.effector("tcp"), tree.effector("flat")
    assert tcp.point == pytest.approx((0.1, 0.0, 0.0))
    turned = rpy_matrix(0.0, math.pi / 2, 0.0)
    np.testing.assert_allclose(np.reshape(tcp.rotation, (3, 3)), turned, atol=1e-12)
    assert flat.rpy is None and not flat.has_frame


def _wrapped(tmp_path, effectors: str):
    (tmp_path / "gripper.urdf").write_text(URDF)
    path = tmp_path / "wrapped.yaml"
    path.write_text(f"version: 1\nurdf: gripper.urdf\neffectors:\n{effectors}")
    return path


def test_a_wrapper_config_amends_a_urdf_effector_by_its_name(tmp_path):
    path = _wrapped(tmp_path, "  - {name: flat, axis: [0, 1, 0]}   # its approach\n"
                              "  - {name: tcp, point: [0.1, 0, 0.02]}\n"
                              "  - {name: extra, joint: spin, point: [0, 0, 0.05]}\n")
    tree = load_arm(path).tree
    _, urdf = parse_urdf(URDF, "gripper.urdf")
    flat, tcp = tree.effector("flat"), tree.effector("tcp")
    assert flat.axis == (0.0, 1.0, 0.0) and flat.point == urdf.effector("flat").point
    assert tcp.point == (0.1, 0.0, 0.02) and tcp.rpy == urdf.effector("tcp").rpy  # frame kept
    assert [e.name for e in tree.effectors] == [e.name for e in urdf.effectors] + ["extra"]


def test_an_amendment_cannot_move_a_urdf_effector_to_another_joint(tmp_path):
    (tmp_path / "gripper.urdf").write_text(URDF.replace(
        '<link name="base"/>', '<link name="base"/><link name="l0"/>').replace(
        '<joint name="spin"', '<joint name="lift" type="prismatic"><parent link="base"/>'
        '<child link="l0"/><axis xyz="0 0 1"/><limit lower="0" upper="1"/></joint>'
        '<joint name="spin"').replace('<parent link="base"/><child link="l1"/>',
                                      '<parent link="l0"/><child link="l1"/>'))
    path = tmp_path / "wrapped.yaml"
    path.write_text("version: 1\nurdf: gripper.urdf\neffectors:\n  - {name: tcp, joint: lift}\n")
    with pytest.raises(ConfigError) as info:
        load_arm(path)
    assert info.value.line == 4 and "comes from the URDF, on joint 'spin'" in str(info.value)


def test_the_bundled_urdf_arm_points_its_gripper_as_the_yaml_one_does():
    from tests.helpers import CONFIGS

    urdf_arm = load_arm(CONFIGS / "openmanipulator_x_urdf.yaml").tree.effector("end_effector")
    yaml_arm = load_arm(CONFIGS / "openmanipulator_x.yaml").tree.effector("end_effector")
    assert urdf_arm.axis == yaml_arm.axis == (1.0, 0.0, 0.0)
    assert urdf_arm.point == pytest.approx(yaml_arm.point)
