"""The collision: section of arm configs: parsing, located errors, saving, bundled configs."""

import pytest

from robopose.collision import CollisionChecker
from robopose.config import load_arm
from robopose.config.arm_file import parse_arm
from robopose.config.arm_save import save_arm
from robopose.config.source import Document
from robopose.errors import ConfigError
from robopose.model.collision_spec import Box, Capsule, Sphere
from tests.helpers import CONFIGS

ARM = """\
version: 1
joints:
  - {name: a, axis: [0, 0, 1], xyz: [0, 0, 0.05], limits: [-2, 2]}
  - {name: b, parent: a, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-2, 2]}
effectors:
  - {name: tip, joint: b, point: [0.1, 0, 0]}
"""

FULL = ARM + """\
collision:
  radius: 0.02
  radii: {b: 0.01}
  floor: -0.01
  shapes:
    base:
      - {type: box, size: [0.1, 0.1, 0.04], xyz: [0, 0, 0.02]}
    b:
      - {type: capsule, from: [0, 0, 0], to: [0.1, 0, 0], radius: 0.012}
      - {type: sphere, center: [0.1, 0, 0], radius: 0.02}
  keep_out:
    wall: {size: [0.05, 1, 1], xyz: [0.4, 0, 0.5], rpy: [0, 0, 0.3]}
  allowed:
    - {pair: [a, floor], reason: sits on it}
    - {pair: [base, b]}
"""


def parse(text: str):
    return parse_arm(Document(text, "arm.yaml"))


def test_full_section():
    spec = parse(FULL).collision
    assert spec.radius == 0.02 and spec.link_radii == (("b", 0.01),) and spec.floor == -0.01
    shapes = dict(spec.shapes)
    assert shapes["base"] == (Box((0.1, 0.1, 0.04), (0, 0, 0.02)),)
    assert shapes["b"] == (Capsule(0.012, (0, 0, 0), (0.1, 0, 0)), Sphere(0.02, (0.1, 0, 0)))
    assert spec.boxes[0].name == "wall" and spec.boxes[0].box.rpy == (0, 0, 0.3)
    assert [(p.first, p.second, p.reason) for p in spec.allowed] == [
        ("a", "floor", "sits on it"), ("base", "b", "")]
    assert parse(ARM).collision is None
    assert parse(ARM + "collision: {floor: false}\n").collision.floor is None
    assert parse(ARM + "collision: {}\n").collision.floor == 0.0


@pytest.mark.parametrize(("old", "new", "message"), [
    ("radius: 0.02", "radius: -0.02", "arm.yaml:8: collision.radius: expected a positive number"),
    ("radius: 0.02", "radius: .inf", "arm.yaml:8: collision.radius: expected a finite number"),
    ("radius: 0.02", "radius: 0.02\n  margin: 1", "arm.yaml:9: collision.margin: unknown key 'margin'"),
    ("radii: {b: 0.01}", "radii: {c: 0.01}",
     "arm.yaml:9: collision.radii.c: unknown link 'c'; links: base, a, b"),
    ("radii: {b: 0.01}", "radii: {b: 0}", "arm.yaml:9: collision.radii.b: expected a positive number"),
    ("floor: -0.01", "floor: low", "arm.yaml:10: collision.floor: expected a number, got 'low'"),
    ("size: [0.1, 0.1, 0.04]", "size: [0.1, 0, 0.04]",
     "arm.yaml:13: collision.shapes.base[0].size[1]: expected a positive length"),
    ("type: sphere,", "type: ball,", "arm.yaml:16: collision.shapes.b[1].type: expected one of sphere"),
    ("to: [0.1, 0, 0], radius: 0.012", "to: [0.1, 0, 0]",
     "arm.yaml:15: collision.shapes.b[0]: missing key 'radius'"),
    ("center: [0.1, 0, 0]", "centre: [0.1, 0, 0]",
     "arm.yaml:16: collision.shapes.b[1].centre: unknown key 'centre'"),
    ("    b:\n      - {type: capsule", "    c:\n      - {type: capsule",
     "arm.yaml:14: collision.shapes.c: unknown link 'c'"),
    ("wall: {", "b: {", "arm.yaml:18: collision.keep_out.b: keep-out box 'b' has the name of a link"),
    ("pair: [a, floor]", "pair: [a, table]",
     "arm.yaml:20: collision.allowed[0].pair[1]: unknown link or world body 'table'"),
    ("pair: [base, b]", "pair: [base]", "arm.yaml:21: collision.allowed[1].pair: expected two names"),
    ("floor: -0.01", "floor: false",
     "arm.yaml:20: collision.allowed[0].pair[1]: unknown link or world body 'floor'"),
])
def test_errors_say_file_line_and_key(old, new, message):
    assert old in FULL
    with pytest.raises(ConfigError) as info:
        parse(FULL.replace(old, new, 1))
    assert message in str(info.value)


def test_save_keeps_the_section(tmp_path):
    arm = parse(FULL)
    again = load_arm(save_arm(arm, tmp_path / "copy.yaml").source)
    assert again.collision == arm.collision


@pytest.mark.parametrize("name", sorted(p.name for p in CONFIGS.glob("*.yaml")))
def test_every_bundled_config_has_shapes_and_collision_free_named_poses(name):
    arm = load_arm(CONFIGS / name)
    assert arm.collision is not None
    checker = CollisionChecker(arm.tree, arm.collision)
    for pose_name in {"home", "rest", *(n for n, _ in arm.poses)}:
        assert not checker.collides(arm.named_pose(pose_name)), (name, pose_name)

