"""Servo-side calibration adopted, not refused: the connect check, ``calibrate --adopt`` and
``--clear``, and a Koch follower left as LeRobot calibrates it."""

from __future__ import annotations

import math
import textwrap

import pytest

import robopose.sim as sim
from robopose.cli.calibrate import write_changes
from robopose.cli.main import main
from robopose.config import load_arm
from robopose.drivers import ArmLink, DynamixelBus
from robopose.drivers.calibration_frames import adopt, clear
from robopose.errors import ServoMismatch
from robopose.model.servo_registers import ServoRegisters
from tests.drivers.calibration_arms import CONFIGS, comment_lines, copy_config

KOCH = textwrap.dedent("""\
    # Koch v1.1 follower as LeRobot wires it: IDs 1-6, XL430-W250 x2 and XL330-M288 x4.
    version: 1
    name: Koch follower
    joints:
      - {name: shoulder_pan, axis: [0, 0, 1], xyz: [0, 0, 0.05], limits: [-2.0, 2.0]}
      - {name: shoulder_lift, parent: shoulder_pan, axis: [0, 1, 0], xyz: [0, 0, 0.04], limits: [-1.8, 1.8]}
      - {name: elbow_flex, parent: shoulder_lift, axis: [0, 1, 0], xyz: [0, 0, 0.11], limits: [-1.6, 1.6]}
      - {name: wrist_flex, parent: elbow_flex, axis: [0, 1, 0], xyz: [0.1, 0, 0], limits: [-1.7, 1.7]}
      - {name: wrist_roll, parent: wrist_flex, axis: [1, 0, 0], xyz: [0.05, 0, 0], limits: [-2.8, 2.8]}
      - {name: gripper, parent: wrist_roll, axis: [0, 0, 1], xyz: [0.03, 0, 0], limits: [-0.2, 1.5]}
    effectors:
      - {name: tip, joint: gripper, point: [0.06, 0, 0]}
    servos:   # calibrated by hand against servos without a calibration of their own
      shoulder_pan: {id: 1, model: XL430-W250, offset: 0.12}
      shoulder_lift: {id: 2, model: XL430-W250, direction: -1, offset: -0.3}
      elbow_flex: {id: 3, model: XL330-M288, offset: 0.25}
      wrist_flex: {id: 4, model: XL330-M288, direction: -1, offset: 0.05}
      wrist_roll: {id: 5, model: XL330-M288, offset: -0.08}
      gripper: {id: 6, model: XL330-M288, offset: 0.4}
    bus: {port: null, baudrate: 1000000, protocol: 2}
    """)
LEROBOT_MIDDLE = {"shoulder_pan": 0.1, "shoulder_lift": -0.6, "elbow_flex": 0.6, "wrist_flex": 0.2,
                  "wrist_roll": 0.0, "gripper": 0.5}  # the pose the person held at homing [rad]


def _raw(spec, q):
    """The servo's shaft position [ticks] for joint value q through the config as written
    (no registers)."""
    m = spec.servo_model
    return round(m.zero_tick + (spec.direction * spec.ratio * q + spec.offset) / m.rad_per_tick)


def _turn_raw(servo, shaft: int) -> None:
    """Turn a servo by hand to shaft position ``shaft`` [ticks], whatever its registers: Present
    Position = shaft + Homing Offset, mirrored (4096 - shaft + Homing Offset) when reversed."""
    homing = servo.get("Homing Offset")
    servo.turn_by_hand(4096 - shaft + homing if servo.get("Drive Mode") & 1 else shaft + homing)


def _shaft(servo) -> int:
    homing = servo.get("Homing Offset")
    present = servo.present_position
    return 4096 - (present - homing) if servo.get("Drive Mode") & 1 else present - homing


def _lerobot(sim_bus, arm, reversed_joints=()):
    """Calibrate the simulated servos as lerobot-calibrate leaves a Koch arm: extended position
    mode for the arm (current-based position for the gripper), the pose held mid-range read as
    2047 (half-turn homing), Drive Mode reversed where it sets it, the recorded range in the
    position limit registers."""
    for spec in arm.servos:
        servo = sim_bus[spec.id]
        servo.set("Operating Mode", 5 if spec.joint == "gripper" else 4)
        servo.set("Drive Mode", 1 if spec.joint in reversed_joints else 0)
        servo.set("Homing Offset", 0)
        _turn_raw(servo, _raw(spec, LEROBOT_MIDDLE[spec.joint]))
        servo.set("Homing Offset", 2047 - servo.present_position)
        servo.turn_by_hand(2047)  # unchanged shaft: refresh the reading in the new frame
        _turn_raw(servo, _raw(spec, LEROBOT_MIDDLE[spec.joint]))
        servo.set("Min Position Limit", 2047 - 700)
        servo.set("Max Position Limit", 2047 + 700)


def _link(arm, url):
    return ArmLink(arm, DynamixelBus(url, arm.bus.baudrate, arm.bus.protocol, latency_timer_ms=0.5))


@pytest.fixture
def koch(tmp_path):
    path = tmp_path / "koch.yaml"
    path.write_text(KOCH)
    return path


BUNDLED_KOCH = CONFIGS / "koch_v1_1.yaml"


@pytest.mark.parametrize("source", [
    "written here",
    pytest.param("bundled", marks=pytest.mark.skipif(not BUNDLED_KOCH.exists(),
                                                     reason="no bundled Koch config")),
])
@pytest.mark.parametrize("reversed_joints", [(), ("elbow_flex",)], ids=["follower", "elbow reversed"])
def test_a_lerobot_calibrated_koch_is_refused_then_adopted_and_moves_to_the_right_angles(
        koch, source, reversed_joints, capsys):
    if source == "bundled":
        koch.write_text(BUNDLED_KOCH.read_text())
    original = koch.read_text()
    arm = load_arm(koch)
    sim_bus = sim.SimBus.from_arm(arm, clock=sim.RealClock())
    _lerobot(sim_bus, arm, reversed_joints)
    with sim.registered("koch-adopt", sim_bus) as url:
        with pytest.raises(ServoMismatch) as refused:
            _link(arm, url).connect()
        text = str(refused.value)
        homing = sim_bus[1].get("Homing Offset")
        assert (f"id 1 (joint shoulder_pan): Homing Offset is {homing} ticks, the config expects 0 "
                "(servos.shoulder_pan.registers.homing_offset)") in text
        assert f"'robopose calibrate {koch} --port {url} --adopt'" in text
        if reversed_joints:
            assert ("id 3 (joint elbow_flex): Homing Offset is" in text
                    and "Drive Mode has the reverse bit (0) set, the config expects it clear" in text)

        assert main(["calibrate", str(koch), "--port", url, "--adopt"]) == 0
        assert "shoulder_pan: registers Homing Offset 0, normal -> Homing Offset" in capsys.readouterr().out
        assert comment_lines(koch.read_text()) == comment_lines(original)
        adopted = load_arm(koch)
        for spec in adopted.servos:
            assert spec.registers == ServoRegisters(sim_bus[spec.id].get("Homing Offset"),
                                                    spec.joint in reversed_joints,
                                                    5 if spec.joint == "gripper" else 4)
            assert sim_bus[spec.id].get("Homing Offset") != 0  # the servos keep their calibration

        pose = {"shoulder_pan": 0.8, "shoulder_lift": 0.3, "elbow_flex": -0.2, "wrist_flex": 0.4,
                "wrist_roll": 0.5, "gripper": 0.0}  # clear of the table, as a move must start
        for spec in arm.servos:  # a person poses the limp arm
            _turn_raw(sim_bus[spec.id], _raw(spec, pose[spec.joint]))
        link = _link(adopted, url).connect()
        try:
            read = dict(zip([s.joint for s in link.servos], link.read_present()))
        finally:
            link.close()
        for spec in arm.servos:
            assert read[spec.joint] == pytest.approx(pose[spec.joint], abs=2 * math.pi / 4096)

        # shoulder_lift goes 1.2 rad from where it was homed, past the 2047 ± 700 ticks in
        # its position limit registers: in extended mode the servo ignores them
        goal = {"shoulder_pan": 0.0, "shoulder_lift": 0.6, "elbow_flex": -0.3, "wrist_flex": 0.2,
                "wrist_roll": 0.0, "gripper": 0.8}
        target = ",".join(f"{j}={q}" for j, q in goal.items())
        assert main(["move", str(koch), target, "--port", url, "--speed-fraction", "1"]) == 0
        for spec in arm.servos:  # where the shafts really are, through the hand calibration
            assert abs(_shaft(sim_bus[spec.id]) - _raw(spec, goal[spec.joint])) <= 1, spec.joint


def test_clear_zeroes_the_registers_and_every_joint_reads_the_same_angle(koch):
    arm = load_arm(koch)
    sim_bus = sim.SimBus.from_arm(arm)
    _lerobot(sim_bus, arm, ("elbow_flex", "wrist_flex"))
    sim_bus[2].set("Torque Enable", 1)
    with sim.registered("koch-clear", sim_bus) as url:
        write_changes(koch, adopt(load_arm(koch), DynamixelBus(url, latency_timer_ms=0.5)))
        adopted = load_arm(koch)
        link = _link(adopted, url).connect()
        before = link.read_present()
        link.close()
        changes = clear(adopted, DynamixelBus(url, latency_timer_ms=0.5))
        for spec in arm.servos:
            servo = sim_bus[spec.id]
            assert (servo.get("Homing Offset"), servo.get("Drive Mode") & 1) == (0, 0)
        assert sim_bus[2].torque and not sim_bus[1].torque  # torque as it was
        write_changes(koch, changes)
        cleared = load_arm(koch)
        for spec in cleared.servos:
            assert spec.registers == ServoRegisters(
                operating_mode=5 if spec.joint == "gripper" else 4)
        link = _link(cleared, url).connect()
        try:
            assert link.read_present() == pytest.approx(before, abs=2 * math.pi / 4096)
        finally:
            link.close()
        # the hand calibration came back: offsets and directions as first written
        for spec, original in zip(cleared.servos, arm.servos):
            assert spec.direction == original.direction
            assert spec.offset == pytest.approx(original.offset, abs=2 * math.pi / 4096)


def test_clear_moves_a_servo_side_calibration_the_config_never_recorded_into_it(tmp_path, simbus):
    path = copy_config("openmanipulator_x.yaml", tmp_path)
    arm = load_arm(path)
    sim_bus, url = simbus(arm, joint_values={"joint2": 0.4})
    sim_bus[12].set("Homing Offset", 300)
    sim_bus[12].set("Drive Mode", 1)
    sim_bus[12].turn_by_hand(2048)  # reads 0 rad through the config, in the servo's own frame
    write_changes(path, clear(arm, DynamixelBus(url, latency_timer_ms=0.5)))
    cleared = load_arm(path)
    assert (sim_bus[12].get("Homing Offset"), sim_bus[12].get("Drive Mode")) == (0, 0)
    link = _link(cleared, url).connect()
    try:
        read = dict(zip([s.joint for s in link.servos], link.read_present()))
    finally:
        link.close()
    assert read["joint2"] == pytest.approx(0.0, abs=2 * math.pi / 4096)
    assert cleared.servo("joint2").direction == -arm.servo("joint2").direction
    assert read["joint1"] == pytest.approx(0.0, abs=2 * math.pi / 4096)


def test_recorded_registers_that_match_connect_and_others_are_refused_with_both_values(koch):
    text = KOCH.replace("shoulder_pan: {id: 1, model: XL430-W250, offset: 0.12}",
                        "shoulder_pan: {id: 1, model: XL430-W250, offset: 0.12,\n"
                        "                 registers: {homing_offset: -500, reverse: true, "
                        "operating_mode: 4}}")
    koch.write_text(text)
    arm = load_arm(koch)
    assert arm.servo("shoulder_pan").registers == ServoRegisters(-500, True, 4)
    sim_bus = sim.SimBus.from_arm(arm)  # the simulated servo holds what the config recorded
    with sim.registered("koch-match", sim_bus) as url:
        link = _link(arm, url).connect()
        assert link.read_present()[0] == pytest.approx(0.0, abs=2 * math.pi / 4096)
        link.close()
        sim_bus[1].set("Operating Mode", 3)
        sim_bus[1].set("Homing Offset", -499)
        with pytest.raises(ServoMismatch) as refused:
            link.connect()
    message = str(refused.value)
    assert "Homing Offset is -499 ticks, the config expects -500" in message
    assert ("operating mode is position (3), the config was calibrated in extended position "
            "mode (4)") in message
    assert "--clear' zeroes the registers" in message


@pytest.mark.parametrize("registers, says", [
    ("{homing_offset: 2000000}", "homing_offset: expected an integer in -1044479..1044479"),
    ("{reverse: 1}", "reverse: expected true or false"),
    ("{operating_mode: 1}", "operating_mode: expected one of 3, 4, 5"),
    ("{offset: 3}", "unknown key 'offset'"),
])
def test_bad_registers_are_refused_at_their_line(koch, registers, says):
    from robopose.errors import ConfigError

    koch.write_text(KOCH.replace("gripper: {id: 6, model: XL330-M288, offset: 0.4}",
                                 f"gripper: {{id: 6, model: XL330-M288, registers: {registers}}}"))
    with pytest.raises(ConfigError, match=says) as refused:
        load_arm(koch)
    assert refused.value.line == 19


def test_an_ax12_has_no_registers_to_record(tmp_path):
    from robopose.errors import ConfigError

    path = copy_config("phantomx_pincher.yaml", tmp_path)
    path.write_text(path.read_text().replace(
        "base: {id: 1, model: AX-12A,", "base: {id: 1, model: AX-12A, registers: {reverse: true},"))
    with pytest.raises(ConfigError, match="AX-12A has no Homing Offset"):
        load_arm(path)


def test_a_save_writes_the_recorded_registers_back(koch, tmp_path):
    from robopose.config import save_arm

    koch.write_text(KOCH.replace("gripper: {id: 6, model: XL330-M288, offset: 0.4}",
                                 "gripper: {id: 6, model: XL330-M288, offset: 0.4,\n"
                                 "            registers: {homing_offset: 1024, reverse: true, "
                                 "operating_mode: 5}}"))
    arm = load_arm(koch)
    save_arm(arm, tmp_path / "fresh.yaml")
    save_arm(arm, koch)  # into the file it came from
    for path in (tmp_path / "fresh.yaml", koch):
        assert load_arm(path).servo("gripper").registers == ServoRegisters(1024, True, 5)
        assert load_arm(path).servo("wrist_roll").registers == ServoRegisters()
    assert "registers" not in (tmp_path / "fresh.yaml").read_text().split("gripper:")[0]
