"""xacro descriptions: a multi-package tree (package.xml files, $(find), includes, arguments, a
mimic finger, a gazebo include of a package that is not installed) loads as the same arm as
its plain URDF; errors name the xacro file and line."""

import logging
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from robopose.config import load_arm
from robopose.config.urdf_collision import load_urdf_robot
from robopose.config.xacro_expand import command_line_arguments, expand
from robopose.errors import ConfigError
from robopose.model import forward, joint_frames

DATA = Path(__file__).parent.parent / "data" / "xacro"
TOP = DATA / "demo_arm_description" / "urdf" / "demo_arm.urdf.xacro"
BROKEN = DATA / "broken"


def _same_arm(a, b):
    assert a.names == b.names
    for ja, jb in zip(a.joints, b.joints):
        assert (ja.parent, ja.kind, ja.mimic) == (jb.parent, jb.kind, jb.mimic)
        np.testing.assert_allclose(ja.axis, jb.axis, atol=1e-15)
        np.testing.assert_allclose(ja.origin_xyz, jb.origin_xyz, atol=1e-15)
        np.testing.assert_allclose(ja.origin_rpy, jb.origin_rpy, atol=1e-15)
        assert (ja.lower, ja.upper) == pytest.approx((jb.lower, jb.upper), abs=1e-15)
    assert a.effector_names == b.effector_names
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(a.lower, a.upper)
        fa, fb = forward(a, a.clip(q)), forward(b, b.clip(q))
        for name in fa:
            np.testing.assert_allclose(fa[name], fb[name], atol=1e-12)
        np.testing.assert_allclose(joint_frames(a, a.clip(q)), joint_frames(b, b.clip(q)),
                                   atol=1e-12)


def test_the_description_tree_loads_as_its_plain_urdf():
    xacro_arm = load_arm(TOP)
    urdf_arm = load_arm(DATA / "demo_arm.urdf")
    _same_arm(xacro_arm.tree, urdf_arm.tree)
    assert xacro_arm.name == "demo_arm"


def test_the_mimic_finger_follows_its_leader():
    tree = load_arm(TOP).tree
    assert tree.followers == ("right_finger",)
    pose = tree.pose(left_finger=0.015)
    assert pose["right_finger"] == pytest.approx(0.015)
    points = forward(tree, pose)
    gap = np.linalg.norm(points["left_finger_link"] - points["right_finger_link"])
    assert gap == pytest.approx(0.03 + 2 * 0.015, abs=1e-12)


def test_packages_are_found_by_their_package_xml_name_not_their_folder():
    expansion = expand(TOP)
    # grippers/demo_gripper holds package 'demo_gripper_description'
    assert any(f.endswith("grippers/demo_gripper/urdf/gripper.xacro") for f in expansion.files)
    assert expansion.missing == ["demo_gazebo_plugins"]


def test_a_gazebo_include_of_a_missing_package_is_one_warning(caplog):
    with caplog.at_level(logging.WARNING, logger="robopose.config.xacro_expand"):
        load_arm(TOP)
    messages = [r.getMessage() for r in caplog.records]
    assert len(messages) == 1, messages
    assert "'demo_gazebo_plugins' not found" in messages[0]
    assert messages[0].startswith(str(TOP))
    assert "\n" not in messages[0]


def test_arguments_from_the_call_the_command_line_and_a_wrapper_config():
    small = load_urdf_robot(TOP, {"use_gripper": "false"}).tree
    assert small.names == ("waist", "shoulder", "elbow")
    big = load_urdf_robot(TOP, {"robot_model": "demo200", "use_gripper": "false"}).tree
    assert big.joint("waist").origin_xyz[2] == pytest.approx(0.06 + 0.01)
    wrapped = load_arm(DATA / "demo_arm.yaml")
    assert wrapped.tree.names == ("waist", "shoulder", "elbow")
    assert wrapped.tree.joint("waist").origin_xyz[2] == pytest.approx(0.07)
    assert [s.id for s in wrapped.servos] == [1, 2, 3]
    assert dict(wrapped.poses)["home"]["elbow"] == 1.0
    # The command line wins over the config's xacro_args.
    with command_line_arguments((("robot_model", "demo100"),)):
        again = load_arm(DATA / "demo_arm.yaml")
    assert again.tree.joint("waist").origin_xyz[2] == pytest.approx(0.06)
    assert load_arm(DATA / "demo_arm.yaml").tree.joint("waist").origin_xyz[2] == pytest.approx(0.07)


def test_a_prefix_argument_renames_every_joint():
    tree = load_urdf_robot(TOP, {"prefix": "left_"}).tree
    assert tree.names == ("left_waist", "left_shoulder", "left_elbow", "left_left_finger",
                          "left_right_finger")
    assert tree.mimic("left_right_finger").joint == "left_left_finger"


def test_an_undefined_argument_names_the_file_the_line_and_the_fix():
    with pytest.raises(ConfigError) as info:
        load_arm(BROKEN / "needs_arg.urdf.xacro")
    text = str(info.value)
    assert text == (f"{BROKEN / 'needs_arg.urdf.xacro'}:7: xacro: undefined xacro argument "
                    "'height': give it as --xacro-arg height:=VALUE or under xacro_args: in the "
                    "config")
    with command_line_arguments((("height", "0.25"),)):
        tree = load_arm(BROKEN / "needs_arg.urdf.xacro").tree
    assert tree.joint("j").origin_xyz == (0.0, 0.0, 0.25)


def test_a_missing_package_the_kinematics_needed_says_so():
    with pytest.raises(ConfigError) as info:
        load_arm(BROKEN / "needs_missing.urdf.xacro")
    text = str(info.value)
    assert text.startswith(f"{BROKEN / 'needs_missing.urdf.xacro'}:6: xacro: unknown macro name: "
                           "xacro:missing_arm")
    assert "package 'demo_missing_description' not found" in text
    assert "the kinematics may need them" in text


def test_a_urdf_error_inside_an_included_macro_is_at_the_macro_bodys_line():
    with pytest.raises(ConfigError) as info:
        load_arm(BROKEN / "bad_limit.urdf.xacro")
    assert str(info.value) == (f"{BROKEN / 'bad_limit_macro.xacro'}:9: joint 'j' "
                               "<limit upper=\"abc\">: upper must be a number")


def test_a_link_left_out_with_a_missing_package_says_so(tmp_path):
    (tmp_path / "arm.urdf.xacro").write_text(
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:include filename="$(find nowhere_description)/urdf/base.xacro"/>\n'
        '  <link name="tip"/>\n'
        '  <joint name="j" type="revolute">\n'
        '    <parent link="base_link"/><child link="tip"/>\n'
        '    <limit lower="-1" upper="1"/>\n'
        '  </joint>\n'
        '</robot>\n')
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "arm.urdf.xacro")
    text = str(info.value)
    assert text.startswith(f"{tmp_path / 'arm.urdf.xacro'}:5: joint 'j' <parent link=\"base_link\">"
                           ": unknown link 'base_link'")
    assert "package 'nowhere_description' not found" in text


def test_xacro_errors_are_one_short_line(tmp_path):
    body = "".join(f'<link name="l{i}"/>\n' for i in range(5000))
    (tmp_path / "big.xacro").write_text(
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n' + body
        + '<xacro:property name="p" value="${undefined_name * 2}"/>\n'
        + '<link name="${p}"/>\n</robot>\n')
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "big.xacro")
    text = str(info.value)
    assert "\n" not in text and len(text) < 500
    assert text.startswith(f"{tmp_path / 'big.xacro'}:")
    assert "undefined_name" in text


def test_a_doctype_in_a_xacro_file_is_refused(tmp_path):
    (tmp_path / "bomb.xacro").write_text(
        '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">]>\n'
        '<robot name="r">&a;</robot>\n')
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "bomb.xacro")
    assert str(info.value).startswith(f"{tmp_path / 'bomb.xacro'}:2: XML: document type")


def test_an_oversized_include_is_refused_by_the_file_cap(tmp_path):
    (tmp_path / "huge.xacro").write_bytes(b"<robot>" + b" " * (9 * 1024 * 1024) + b"</robot>")
    (tmp_path / "top.xacro").write_text(
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:include filename="huge.xacro"/>\n</robot>\n')
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "top.xacro")
    assert "huge.xacro: file too large" in str(info.value)


def test_without_the_xacro_package_one_line_says_how_to_install_it(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "xacro", None)  # makes `import xacro` fail
    with pytest.raises(ConfigError) as info:
        load_arm(TOP)
    text = str(info.value)
    assert text == ("reading a .xacro file needs the xacro package: "
                    "pip install 'robopose[xacro]'")
    # From a config, at its urdf: line.
    (tmp_path / "arm.yaml").write_text(f"version: 1\nurdf: {TOP}\n")
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "arm.yaml")
    assert str(info.value).startswith(f"{tmp_path / 'arm.yaml'}:2: urdf: ")
    assert str(info.value).endswith("pip install 'robopose[xacro]'")


def test_xacro_args_are_checked(tmp_path):
    (tmp_path / "a.yaml").write_text(
        f"version: 1\nurdf: {DATA / 'demo_arm.urdf'}\nxacro_args: {{robot_model: px}}\n")
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "a.yaml")
    assert str(info.value).startswith(f"{tmp_path / 'a.yaml'}:3: xacro_args: xacro_args apply")
    (tmp_path / "b.yaml").write_text(
        f"version: 1\nurdf: {TOP}\nxacro_args:\n  robot_model: [1, 2]\n")
    with pytest.raises(ConfigError) as info:
        load_arm(tmp_path / "b.yaml")
    assert str(info.value).startswith(f"{tmp_path / 'b.yaml'}:4: xacro_args.robot_model:")


def test_find_resolves_mesh_paths_too():
    robot = load_urdf_robot(TOP)
    assert math.isfinite(robot.tree.joint("waist").upper)
    assert robot.warnings == ()
