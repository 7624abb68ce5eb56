"""ArmLink: the connect check, the limits in force, torque on without a jump."""

import math
from pathlib import Path

import numpy as np
import pytest

import robopose.sim as sim
from robopose.drivers import ArmLink, DynamixelBus
from robopose.errors import BusError, ServoMismatch, UnsafeCommand


def _link(arm, url):
    return ArmLink(arm, DynamixelBus(url, arm.bus.baudrate, arm.bus.protocol, latency_timer_ms=0.5))


def _writes(sim_bus):
    """Record every instruction byte the host sends (Protocol 2.0 INST at offset 7)."""
    seen = []
    sim_bus.listeners.append(lambda tr: seen.append(tr.request[7]))
    return seen


def test_connect_reads_every_servo_and_writes_nothing(omx, simbus):
    sim_bus, url = simbus(omx)
    seen = _writes(sim_bus)
    link = _link(omx, url).connect()
    assert [s.joint for s in link.servos] == ["joint1", "joint2", "joint3", "joint4", "gripper"]
    assert set(seen) <= {0x01, 0x02}  # ping and read only
    assert all(sim_bus[i].get("Torque Enable") == 0 for i in link.ids)
    link.close()


def test_missing_and_wrong_servos_are_listed_in_one_error(omx, simbus):
    sim_bus, url = simbus(omx)
    sim_bus.remove(12)
    sim_bus.remove(14)
    sim_bus.add(sim.SimServo("XL430-W250", 14, baudrate=1_000_000))
    with pytest.raises(ServoMismatch) as info:
        _link(omx, url).connect()
    err = info.value
    text = str(err)
    assert "id 12 (XM430-W350, joint joint2): no reply" in text
    assert "id 14 (joint joint4): expected XM430-W350 (model 1020), found XL430-W250 (model 1060)" in text
    assert (12, "XM430-W350") in err.expected and (14, "XL430-W250") in err.found
    assert all(i != 12 for i, _ in err.found)
    assert all(sim_bus[i].get("Torque Enable") == 0 for i in (11, 13, 15))


def test_a_servo_in_velocity_mode_is_refused(omx, simbus):
    sim_bus, url = simbus(omx)
    sim_bus[13].set("Operating Mode", 1)
    with pytest.raises(ServoMismatch, match=r"id 13 \(joint joint3\): operating mode velocity"):
        _link(omx, url).connect()


def test_an_ax12_in_wheel_mode_is_refused(pincher, simbus):
    sim_bus, url = simbus(pincher)
    sim_bus[3].set("CW Angle Limit", 0)
    sim_bus[3].set("CCW Angle Limit", 0)
    with pytest.raises(ServoMismatch, match=r"id 3 \(joint elbow\): in wheel mode"):
        _link(pincher, url).connect()


def test_limits_are_the_joints_narrowed_by_the_servo_registers(omx, simbus):
    sim_bus, url = simbus(omx)
    sim_bus[11].set("Min Position Limit", 1024)  # −π/2
    sim_bus[11].set("Max Position Limit", 3000)
    link = _link(omx, url).connect()
    j1 = link.link_for("joint1")
    assert j1.lower == pytest.approx(-math.pi / 2)
    assert j1.upper == pytest.approx((3000 - 2048) * 2 * math.pi / 4096)
    assert (j1.tick_low, j1.tick_high) == (1024, 3000)
    j2 = link.link_for("joint2")
    assert (j2.lower, j2.upper) == pytest.approx((-1.5, 1.5))  # the tree is narrower than 0..4095
    link.close()


def test_limits_that_miss_the_joint_range_are_a_connect_error(omx, simbus):
    sim_bus, url = simbus(omx)
    sim_bus[12].set("Min Position Limit", 4000)
    expected = r"id 12 \(joint joint2\): the servo's position limits 4000\.\.4095"
    with pytest.raises(ServoMismatch, match=expected):
        _link(omx, url).connect()


def test_torque_on_with_a_stale_goal_does_not_move(omx, simbus):
    sim_bus, url = simbus(omx, goals={11: 3500, 12: 600})
    link = _link(omx, url).connect()
    before = [sim_bus[i].get("Present Position") for i in link.ids]
    link.torque_on()
    sim_bus.step(1.0)
    after = [sim_bus[i].get("Present Position") for i in link.ids]
    assert all(sim_bus[i].get("Torque Enable") == 1 for i in link.ids)
    assert max(abs(a - b) for a, b in zip(after, before)) <= 1
    link.close()


def test_a_servo_standing_at_a_limit_holds_inside_the_goal_range(omx, simbus):
    # joint2's upper limit, 1.5 rad, is 3025.85 ticks: the range ends at 3025, the servo stands
    # at 3026. Torque on holds it at the limit, one tick away, and opens no wider range.
    sim_bus, url = simbus(omx, joint_values={"joint2": 1.5})
    link = _link(omx, url).connect()
    k = link.ids.index(12)
    high = int(link.ticks.strict_high[k])
    assert sim_bus[12].get("Present Position") == high + 1
    link.torque_on()
    assert sim_bus[12].get("Goal Position") == high
    assert int(link.ticks.tick_high[k]) == high
    link.close()


def test_protocol_1_link_reads_and_converts(pincher, simbus):
    values = {"base": 0.5, "elbow": -0.3}
    _sim_bus, url = simbus(pincher, joint_values=values)
    link = _link(pincher, url).connect()
    pose = link.read_pose()
    assert pose["base"] == pytest.approx(0.5, abs=0.006) and pose["elbow"] == pytest.approx(-0.3, abs=0.006)
    link.close()


def test_the_link_refuses_a_bus_of_another_protocol(omx):
    with pytest.raises(BusError, match="protocol 1"):
        ArmLink(omx, DynamixelBus("sim://none", protocol=1))


@pytest.mark.parametrize("bad", [100.0, math.nan, math.inf, -1e308])
def test_send_goals_refuses_a_goal_outside_the_tick_range_and_sends_nothing(omx, simbus, bad):
    sim_bus, url = simbus(omx)
    link = _link(omx, url).connect()
    seen = _writes(sim_bus)
    before = [sim_bus[i].get("Goal Position") for i in link.ids]
    wanted = np.zeros(len(link.servos))
    wanted[1] = bad
    with pytest.raises(UnsafeCommand, match="joint 'joint2'"):
        link.send_goals(wanted)
    assert 0x83 not in seen and [sim_bus[i].get("Goal Position") for i in link.ids] == before
    ticks = link.send_goals(link.upper())  # the limits themselves round into the range
    assert np.all(ticks <= [s.tick_high for s in link.servos])
    link.close()


def _calibrated(arm, seed):
    """``arm`` with a seeded, non-zero offset [rad] and direction on every servo, kept small
    enough that the servo still reaches most of its joint's range."""
    import dataclasses

    rng = np.random.default_rng(seed)
    servos = tuple(dataclasses.replace(s, offset=float(rng.uniform(-0.3, 0.3)),
                                       direction=int(rng.choice([-1, 1])))
                   for s in arm.servos)
    return dataclasses.replace(arm, servos=servos)


CONFIG_NAMES = ["openmanipulator_x", "planar_branching", "phantomx_pincher", "planar_3link"]


@pytest.mark.parametrize("calibrate", [False, True], ids=["as bundled", "offset and direction"])
@pytest.mark.parametrize("name", CONFIG_NAMES)
def test_a_commanded_value_is_measured_back_within_a_tick(name, calibrate, connect):
    """Every bundled config, end to end: joint value → goal ticks → the simulated servo moves →
    Present Position → joint value; and the raw ticks are the config's formula."""
    from robopose.config import load_arm

    arm = load_arm(Path(__file__).resolve().parents[2] / "configs" / f"{name}.yaml")
    if calibrate:
        arm = _calibrated(arm, seed=len(name))
    link, sim_bus, _ = connect(arm)
    link.torque_on()
    rng = np.random.default_rng(7)
    per_tick = link.ticks.joint_per_tick
    for _ in range(3):
        wanted = rng.uniform(link.lower(), link.upper())
        link.send_goals(wanted)
        sim_bus.step(30.0)
        measured = link.read_present()
        assert np.all(np.abs(measured - wanted) <= 0.5 * per_tick + 1e-12), (wanted, measured)
        for s, q in zip(link.servos, wanted):
            m = s.model
            tick = m.zero_tick + (s.spec.direction * s.spec.ratio * q + s.spec.offset) / m.rad_per_tick
            assert abs(sim_bus[s.id].get("Present Position") - tick) <= 0.5 + 1e-9


@pytest.mark.parametrize("name", CONFIG_NAMES)
def test_limits_in_force_are_the_tree_and_the_registers(name, simbus):
    from robopose.config import load_arm

    arm = _calibrated(load_arm(Path(__file__).resolve().parents[2] / "configs" / f"{name}.yaml"), 3)
    sim_bus, url = simbus(arm)
    registers = {}
    for spec in arm.servos:
        m = spec.servo_model
        span = m.max_tick - m.min_tick
        registers[spec.id] = (m.min_tick + span // 5, m.max_tick - span // 4)
    names = ("CW Angle Limit", "CCW Angle Limit") if arm.bus.protocol == 1 else \
        ("Min Position Limit", "Max Position Limit")
    for servo_id, (low, high) in registers.items():
        sim_bus[servo_id].set(names[0], low)
        sim_bus[servo_id].set(names[1], high)
    link = _link(arm, url).connect()
    for s in link.servos:
        low, high = registers[s.id]
        m, spec = s.model, s.spec
        ends = sorted(((t - m.zero_tick) * m.rad_per_tick - spec.offset) / (spec.direction * spec.ratio)
                      for t in (low, high))
        i = arm.tree.index(s.joint)
        lo, hi = max(arm.tree.lower[i], ends[0]), min(arm.tree.upper[i], ends[1])
        assert (s.lower, s.upper) == pytest.approx((lo, hi), abs=1e-12), s.joint
        assert low <= s.tick_low <= s.tick_high <= high


@pytest.mark.parametrize("item, value, says", [
    ("Homing Offset", 1024, "Homing Offset is 1024 ticks"),
    ("Homing Offset", -7, "Homing Offset is -7 ticks"),
    ("Drive Mode", 1, "reverse bit"),
    ("Drive Mode", 5, "reverse bit"),
])
def test_a_servo_calibrated_in_its_own_registers_is_refused(item, value, says, simbus):
    from robopose.config import load_arm

    arm = load_arm(Path(__file__).resolve().parents[2] / "configs" / "planar_branching.yaml")
    sim_bus, url = simbus(arm)
    sim_bus[8].set(item, value)  # r_elbow, direction -1 in the config
    seen = _writes(sim_bus)
    with pytest.raises(ServoMismatch, match=rf"id 8 \(joint r_elbow\): .*{says}.*servos.r_elbow.direction"):
        _link(arm, url).connect()
    assert set(seen) <= {0x01, 0x02}


def test_time_based_profile_alone_is_accepted(omx, simbus):
    sim_bus, url = simbus(omx)
    sim_bus[12].set("Drive Mode", 4)  # time-based profile, not reversed
    assert _link(omx, url).connect().link_for("joint2").id == 12


@pytest.mark.parametrize("arm_name", ["omx", "pincher"])
def test_torque_on_outside_the_position_limits_is_refused_without_a_write(arm_name, request, simbus,
                                                                          goal_writes):
    """Moved by hand past the Max Position Limit: Goal := Present would be refused and the servo
    would run to its stale goal, so torque stays off and nothing is written."""
    arm = request.getfixturevalue(arm_name)
    spec = arm.servos[1]
    high = spec.servo_model.max_tick - 200
    sim_bus, url = simbus(arm, goals={spec.id: spec.servo_model.zero_tick - 100})
    link = _link(arm, url).connect()
    table = link.table
    sim_bus[spec.id].set(table.max_position.name, high)
    link.close()
    link.connect()
    sim_bus[spec.id].turn_by_hand(high + 50)
    seen = goal_writes(sim_bus, table.goal_position.address, table.goal_position.size)
    with pytest.raises(BusError, match=rf"torque stays off: id {spec.id} \(joint {spec.joint}\) "
                                       rf"is at {high + 50} ticks, outside 0\.\.{high}"):
        link.torque_on()
    assert seen == []
    assert all(sim_bus[i].get("Torque Enable") == 0 for i in link.ids)


def test_torque_on_past_the_tree_limits_leads_in_rather_than_snapping(omx, simbus):
    sim_bus, url = simbus(omx, joint_values={"joint2": 2.0})  # tree limit 1.5, registers 0..4095
    link = _link(omx, url).connect()
    present = link.torque_on()
    k = link.ids.index(12)
    assert present[k] == pytest.approx(2.0, abs=0.002)
    # a goal just inside where it stands is sent as such, not the limit's edge
    sent = link.send_goals(present - 0.01)
    assert sent[k] == sim_bus[12].get("Goal Position") > link.link_for("joint2").tick_high


@pytest.mark.parametrize("arm_name", ["omx", "pincher"])
def test_a_goal_write_lost_on_the_wire_before_torque_on_is_sent_again(arm_name, request, simbus):
    arm = request.getfixturevalue(arm_name)
    spec = arm.servos[0]
    m = spec.servo_model
    sim_bus, url = simbus(arm, goals={spec.id: m.zero_tick + 300})
    link = _link(arm, url).connect()
    ser = link.bus.wire.port.ser
    write, lost = ser.write, []

    def noisy_write(data):  # the first Sync Write (0x83) arrives with a flipped byte
        data = bytes(data)
        inst = data[7] if data[:3] == b"\xff\xff\xfd" else data[4]
        if inst == 0x83 and not lost:
            lost.append(data)
            data = data[:-1] + bytes([data[-1] ^ 0xFF])
        return write(data)

    ser.write = noisy_write
    before = sim_bus[spec.id].get("Present Position")
    link.torque_on()
    sim_bus.step(2.0)
    assert lost and sim_bus[spec.id].get("Present Position") == before
