"""Teach mode: release chosen joints, move them (here: in the sim), capture the pose."""

import pytest

import robopose.sim as sim
from robopose.drivers import capture_pose, release
from robopose.drivers.units import joint_to_ticks
from robopose.errors import UnknownNameError


def test_released_joints_go_limp_and_the_others_hold(omx, connect):
    link, sim_bus, _ = connect(omx, goals={11: 3000})
    assert release(link, ["joint2", "joint4"]) == ["joint2", "joint4"]
    torque = {s.joint: sim_bus[s.id].get("Torque Enable") for s in link.servos}
    assert torque == {"joint1": 1, "joint2": 0, "joint3": 1, "joint4": 0, "gripper": 1}
    assert sim_bus[11].get("Goal Position") == sim_bus[11].get("Present Position")  # no jump


def test_capture_reads_the_arm_where_the_hand_left_it(omx, connect):
    link, sim_bus, _ = connect(omx)
    release(link)
    spec = omx.servo("joint2")
    tick = joint_to_ticks(-0.8, spec, spec.servo_model)
    sim_bus.remove(12)  # a servo moved by hand: rebuilt at its new position
    sim_bus.add(sim.SimServo(spec.model, 12, baudrate=omx.bus.baudrate, position=tick))
    pose = capture_pose(link)
    assert pose["joint2"] == pytest.approx(-0.8, abs=0.002)
    only = capture_pose(link, base=omx.named_pose("home"), joints=["joint2"])
    assert only["joint2"] == pytest.approx(-0.8, abs=0.002)
    assert only["joint3"] == omx.named_pose("home")["joint3"]


def test_capture_clips_into_the_limits(omx, connect):
    spec = omx.servo("joint2")
    link, _, _ = connect(omx, positions={12: joint_to_ticks(1.9, spec, spec.servo_model)})
    assert capture_pose(link)["joint2"] == pytest.approx(1.5)


def test_unknown_joint_lists_the_servoed_ones(omx, connect):
    link, _, _ = connect(omx)
    with pytest.raises(UnknownNameError, match="known: joint1, joint2"):
        release(link, ["elbow"])


def test_teach_by_hand_past_a_limit_then_move_never_jumps_nor_leaves_the_registers(omx, connect,
                                                                                 goal_writes):
    from robopose.drivers import PlayOptions, Streamer, StreamOptions, move_to

    link, sim_bus, clock = connect(omx, goals={12: 700, 13: 3300})
    seen = goal_writes(sim_bus, 116, 4)
    last = {i: sim_bus[i].get("Present Position") for i in link.ids}
    release(link, ["joint2", "joint3"])
    spec = omx.servo("joint2")
    past = joint_to_ticks(1.9, spec, spec.servo_model)  # the tree's limit is 1.5
    sim_bus[12].turn_by_hand(past)
    captured = capture_pose(link)
    assert captured["joint2"] == pytest.approx(1.5)
    link.close()
    link.connect()  # reconnected, as after unplugging the adapter
    report = move_to(Streamer(link, StreamOptions(), clock), omx.named_pose("home"),
                     PlayOptions(transition_speed=1.0))
    assert report.ok, report.fault
    last[12] = past
    caps = dict(zip(link.ids, link.velocity_caps() / 100.0 / link.ticks.joint_per_tick))
    for servo_id, goal in seen:
        if servo_id in (12, 13) and goal in (700, 3300):
            pytest.fail(f"a stale goal was sent to {servo_id}")
        assert 0 <= goal <= 4095
        assert abs(goal - last[servo_id]) <= caps[servo_id] + 1.0, (servo_id, goal, last[servo_id])
        last[servo_id] = goal
    assert link.read_pose()["joint2"] == pytest.approx(omx.named_pose("home")["joint2"], abs=0.01)
