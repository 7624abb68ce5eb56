"""Targeted edits of a config file (set_config_values / update_config_file): only what is set
changes, the file's text stays as written everywhere else."""

from __future__ import annotations

from pathlib import Path

import pytest

from robopose.config import load_arm
from robopose.config.config_edits import DELETE, set_config_values, update_config_file
from robopose.errors import ConfigError


def _changed_lines(before: str, after: str) -> list[tuple[str, str]]:
    import difflib

    out = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(
            None, before.splitlines(), after.splitlines(), autojunk=False).get_opcodes():
        if op != "equal":
            out.append(("\n".join(before.splitlines()[i1:i2]), "\n".join(after.splitlines()[j1:j2])))
    return out


ARM = """\
# A two-joint arm on the bench.
version: 1
joints:
  - {name: joint1, axis: [0, 0, 1], limits: [-3.14159, 3.14159]}
  - {name: joint2, parent: joint1, axis: [0, 1, 0], xyz: [0, 0, 0.05], limits: [-1.5, 1.5]}
effectors:
  - {name: tip, joint: joint2, point: [0.1, 0, 0]}
servos:
  joint1: {id: 11, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  # the second servo drives a 2:1 belt
  joint2: {id: 12, model: XM430-W350, ratio: 2.0, max_velocity: 1.0}
bus:
  port: null          # null: the simulated bus; a real arm: /dev/ttyUSB0 (U2D2)
  baudrate: 1000000
poses:
  home: {joint1: 0.0, joint2: -1.05}
  rest: {joint1: 0.0, joint2: 0.70}
collision:
  radius: 0.015
  allowed:
    # pairs that never meet
    - {pair: [base, joint2], reason: "never in contact"}
    - {pair: [joint1, floor], reason: "turns on the base plate"}
"""


def write_arm(folder: Path) -> Path:
    path = folder / "arm.yaml"
    path.write_text(ARM)
    return path


@pytest.fixture
def omx(tmp_path: Path) -> Path:
    return write_arm(tmp_path)


def test_calibration_values_change_only_their_servo_line(omx: Path) -> None:
    before = omx.read_text()
    set_config_values(omx, {"servos.joint1.offset": 0.0123, "servos.joint1.direction": -1,
                            ("bus", "port"): "/dev/ttyUSB0"})
    after = omx.read_text()
    assert _changed_lines(before, after) == [
        ("  joint1: {id: 11, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}",
         "  joint1: {id: 11, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0, "
         "offset: 0.0123, direction: -1}"),
        # the trailing comment keeps its column
        ("  port: null          # null: the simulated bus; a real arm: /dev/ttyUSB0 (U2D2)",
         "  port: /dev/ttyUSB0  # null: the simulated bus; a real arm: /dev/ttyUSB0 (U2D2)"),
    ]
    arm = load_arm(omx)
    servo = arm.servo("joint1")
    assert servo is not None and servo.offset == 0.0123 and servo.direction == -1
    assert arm.bus.port == "/dev/ttyUSB0"


def test_list_items_by_index_new_sections_and_removals(omx: Path) -> None:
    before = omx.read_text()
    set_config_values(omx, {"joints.1.limits.1": 1.25, "servos.joint2.ratio": DELETE,
                            "collision.allowed.1": DELETE,
                            "mirror": [{"left": "joint1", "right": "joint2"}]})
    after = omx.read_text()
    assert "limits: [-1.5, 1.25]}" in after and "ratio: 2.0" not in after
    assert "joint1, floor" not in after
    assert after.endswith("mirror:\n  - {left: joint1, right: joint2}\n")
    comments = [line for line in before.splitlines() if line.lstrip().startswith("#")]
    assert comments == [line for line in after.splitlines() if line.lstrip().startswith("#")]
    assert load_arm(omx).mirror[0].right == "joint2"


def test_a_file_that_does_not_parse_is_refused_at_its_line_and_left_alone(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    text = "version: 1\njoints:\n  - {name: a, limits: [-1, 1]\n"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"broken.yaml:\d+: .*not saved"):
        set_config_values(path, {"name": "x"})
    assert path.read_text() == text


def test_a_result_that_is_no_longer_a_valid_arm_is_refused_before_writing(omx: Path) -> None:
    before = omx.read_text()
    with pytest.raises(ConfigError, match=r"servos.joint1.direction"):
        set_config_values(omx, {"servos.joint1.direction": 2})
    assert omx.read_text() == before


def test_update_config_file_edits_the_plain_data(omx: Path) -> None:
    def edit(data: dict) -> None:
        data["poses"]["home"]["joint1"] = 0.5
        del data["poses"]["rest"]

    text = update_config_file(omx, edit)
    assert "  home: {joint1: 0.5, joint2: -1.05}\n" in text
    assert "rest:" not in text
    assert dict(load_arm(omx).poses)["home"]["joint1"] == 0.5


def test_a_captured_pose_is_added_to_a_poses_file_as_one_line(tmp_path: Path) -> None:
    from robopose.cli.capture import save_pose

    path = tmp_path / "poses.yaml"
    text = "# poses taken on the bench\nposes:\n  a: {joint1: 0.30}   # first\n"
    path.write_text(text)
    arm = load_arm(write_arm(tmp_path))
    assert save_pose(path, "a", arm.tree.zero_pose().replace({"joint1": 0.5}), arm) == "a_2"
    after = path.read_text()
    assert after.startswith(text) and after.count("\n") == text.count("\n") + 1
    assert "a_2: {joint1: 0.5" in after


def test_a_windows_file_keeps_its_line_ends_on_every_inserted_line(tmp_path: Path) -> None:
    path = tmp_path / "arm.yaml"
    path.write_bytes(ARM.replace("\n", "\r\n").encode())
    set_config_values(path, {("poses", "wave"): {"joint1": 0.5},
                             ("servos", "joint1", "offset"): 0.01,
                             ("mirror",): [{"left": "joint1", "right": "joint2", "sign": -1}]})
    data = path.read_bytes()
    assert data.count(b"\n") == data.count(b"\r\n")  # no bare LF anywhere
    assert load_arm(path).named_pose("wave")["joint1"] == 0.5
    assert _changed_lines(ARM, data.decode().replace("\r\n", "\n"))  # the edit landed


def test_a_unix_file_gets_no_carriage_returns(tmp_path: Path) -> None:
    path = tmp_path / "arm.yaml"
    path.write_text(ARM)
    set_config_values(path, {("poses", "wave"): {"joint1": 0.5}})
    assert b"\r" not in path.read_bytes()


def test_new_keys_with_collections_go_into_block_style_entries_as_block_lines(tmp_path: Path) -> None:
    # Servo entries written in block style, as some people write them: calibration adds
    # limits and registers to them, and a new servo joins them.
    path = tmp_path / "arm.yaml"
    block = ARM.replace(
        "  joint1: {id: 11, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}\n",
        "  joint1:\n    id: 11   # base\n    model: XM430-W350\n    max_velocity: 2.0\n")
    path.write_text(block)
    set_config_values(path, {("servos", "joint1", "limits"): [-1.2, 1.3],
                             ("servos", "joint1", "registers"): {"homing_offset": 0, "reverse": True}})
    text = path.read_text()
    assert "    limits: [-1.2, 1.3]\n" in text
    assert "    registers: {homing_offset: 0, reverse: true}\n" in text
    assert "    id: 11   # base\n" in text
    spec = next(s for s in load_arm(path).servos if s.joint == "joint1")
    assert spec.limits == (-1.2, 1.3) and spec.registers.reverse
