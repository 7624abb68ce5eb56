"""ArmLink: the connect check, the limits in force, torque on without a jump."""

import math

import numpy as np
import pytest

import robopose.sim as sim
from robopose.drivers import ArmLink, DynamixelBus
from robopose.errors import BusError, ServoMismatch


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


def test_send_goals_stays_in_tick_range(omx, simbus):
    _sim_bus, url = simbus(omx)
    link = _link(omx, url).connect()
    ticks = link.send_goals(np.full(len(link.servos), 100.0))
    assert np.all(ticks <= [s.tick_high for s in link.servos])
    link.close()
