"""The hardware panel against sim:// in virtual time: connect check, status, torque, live mode
through the driver's streamer, teach and capture, stop, faults, playback on the bus."""

from dataclasses import replace

import pytest

from robopose.motion import Animation, Loop, Timeline
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import CaptureTarget, HardwareState, LinkStatus, apply_hardware

from .timeline_support import SimPorts, connector, omx_arm

FRAME = 1.0 / 60.0


class Rig:
    """A session on a fresh simulated OpenMANIPULATOR-X; ``frame()`` runs one editor frame."""

    def __init__(self, spawn=None) -> None:
        self.arm = omx_arm()
        self.ports = SimPorts(self.arm)
        kwargs = {"spawn": spawn} if spawn is not None else {}
        self.session = HardwareSession(self.arm, connector(self.ports),
                                       list_ports=lambda: ["/dev/ttyUSB7"], **kwargs)
        self.state = HardwareState()
        self.now = 0.0
        self.pose = self.arm.named_pose("rest")

    def do(self, command):
        self.state = apply_hardware(self.state, command)
        return self.frame()

    def frame(self, animation=None):
        if self.ports.buses and self.session.bus_run is None:  # else playback moves time on
            self.ports.bus.advance_to(self.now)
        self.state = self.session.run(self.state, self.pose, self.now, animation)
        self.now += FRAME
        return self.state

    @property
    def bus(self):
        return self.ports.bus

    def goal_ticks(self):
        return {s.id: s.get("Goal Position") for s in self.bus.servos}

    def present_ticks(self):
        return {s.id: s.get("Present Position") for s in self.bus.servos}


@pytest.fixture
def rig():
    r = Rig()
    yield r
    r.session.close()


def connected(rig):
    state = rig.do(hs.ToggleConnect())
    assert state.status is LinkStatus.CONNECTED, state.check
    return state


def test_connect_check_in_plain_words(rig):
    state = connected(rig)
    assert state.check[1].startswith("Found all 5 servos")
    assert "11 (joint1)" in state.check[1]
    assert [r.id for r in state.servos] == [11, 12, 13, 14, 15]


def test_missing_servo_is_reported_and_nothing_connects(rig):
    real = rig.ports.__call__

    def without_13(port):
        lease = real(port)
        rig.ports.bus.remove(13)
        return lease

    rig.session.connect = connector(rig.ports, resolve=without_13)
    state = rig.do(hs.ToggleConnect())
    assert state.status is LinkStatus.DISCONNECTED
    assert state.check[0].startswith("Found 4 of the 5 servos")
    assert any(line.startswith("Missing: id 13") and "joint3" in line for line in state.check)


def test_port_list_and_selection(rig):
    state = rig.do(hs.RefreshPorts())
    assert state.ports == ("sim://", "/dev/ttyUSB7")
    state = apply_hardware(state, hs.SelectPort(1))
    assert state.port == "/dev/ttyUSB7"
    rig.state = state
    state = rig.do(hs.ToggleConnect())  # no such device here
    assert state.status is LinkStatus.DISCONNECTED and "Could not open" in state.check[0]


def test_status_rows_fill_in_while_polling(rig):
    connected(rig)
    for _ in range(40):
        state = rig.frame()
    row = state.servos[0]
    assert row.temperature is not None and row.load_unit == "mA" and row.errors == ()
    assert row.position == pytest.approx(rig.arm.named_pose("rest")["joint1"], abs=0.01)


def test_torque_per_joint_and_for_all(rig):
    connected(rig)
    state = rig.do(hs.SetTorque(True, ("joint2",)))
    assert rig.bus[12].torque and not rig.bus[11].torque
    assert state.torque_of("joint2") and not state.torque_of("joint1")
    rig.do(hs.SetTorque(True))
    assert all(s.torque for s in rig.bus.servos)
    rig.do(hs.SetTorque(False))
    assert not any(s.torque for s in rig.bus.servos)


def test_live_mode_streams_the_pose_through_the_driver(rig):
    connected(rig)
    rig.do(hs.ToggleLive())
    assert rig.state.live and all(s.torque for s in rig.bus.servos)
    rig.pose = rig.pose.replace({"joint1": 0.6})
    for _ in range(180):  # 3 s: the soft start, then following at the caps
        state = rig.frame()
    assert state.measured["joint1"] == pytest.approx(0.6, abs=0.02)
    assert state.commanded["joint1"] == pytest.approx(0.6, abs=1e-3)


def test_a_pose_changed_during_the_soft_start_gets_a_soft_start_of_its_own(rig):
    connected(rig)
    rig.pose = rig.pose.replace({"joint1": 0.6})
    rig.do(hs.ToggleLive())
    for _ in range(10):
        state = rig.frame()
    assert state.settling
    rig.pose = rig.pose.replace({"joint1": -0.6})  # scrubbed elsewhere meanwhile
    for _ in range(300):
        state = rig.frame()
        if not state.settling:
            break
    assert not state.settling and state.commanded["joint1"] == pytest.approx(-0.6, abs=1e-3)
    assert rig.session.streamer.report().clamps.total == 0  # no jump to the new pose


def test_the_playback_keeps_to_the_live_ticks(rig):
    period = 1.0 / rig.session.options.rate_hz
    step = rig.session.playback_step
    assert step(HardwareState(), 0.1) == 0.1  # not live: the frame's time
    assert step(HardwareState(live=True, settling=True), 0.1) == 0.0  # the arm is on its way
    assert step(HardwareState(live=True), 0.1) == pytest.approx(period)  # a slow frame
    assert step(HardwareState(live=True), 0.5 * period) == pytest.approx(0.5 * period)


def test_live_mode_never_exceeds_the_step_cap(rig):
    connected(rig)
    rig.do(hs.ToggleLive())
    for _ in range(60):  # let the soft start finish
        rig.frame()
    rig.pose = rig.pose.replace({"joint1": 3.0})
    previous = rig.state.commanded["joint1"]
    cap = rig.arm.servo("joint1").velocity_cap / rig.session.options.rate_hz
    for _ in range(20):
        state = rig.frame()
        assert abs(state.commanded["joint1"] - previous) <= cap + 1e-9
        previous = state.commanded["joint1"]
    assert state.clamps > 0


def test_stop_holds_the_arm_within_one_tick(rig):
    connected(rig)
    rig.do(hs.ToggleLive())
    rig.pose = rig.pose.replace({"joint1": 1.0})
    for _ in range(40):
        rig.frame()
    state = rig.do(hs.Stop())
    assert not state.live
    held = rig.goal_ticks()
    assert held == rig.present_ticks() or all(
        abs(held[i] - rig.present_ticks()[i]) <= 2 for i in held)
    rig.pose = rig.pose.replace({"joint1": -1.0})
    for _ in range(10):
        rig.frame()
    assert rig.goal_ticks() == held


def test_a_fault_in_the_sim_is_named_and_stops_streaming(rig):
    connected(rig)
    rig.do(hs.ToggleLive())
    for _ in range(5):
        rig.frame()
    rig.bus.raise_hardware_error(13, "overload")
    state = rig.frame()
    assert not state.live and state.status is LinkStatus.FAULTED
    assert "servo 13" in state.fault and "joint3" in state.fault
    assert "overload" in state.fault.lower()
    sent = rig.goal_ticks()
    rig.pose = rig.pose.replace({"joint1": 1.0})
    for _ in range(5):
        rig.frame()
    assert rig.goal_ticks() == sent  # nothing streams after the fault


def test_teach_releases_joints_and_captures_the_measured_pose(rig):
    rig.ports.joint_values = {"joint1": 0.785}  # where the hand left it
    connected(rig)
    state = rig.do(hs.Teach(("joint1",)))
    assert state.taught == ("joint1",)
    assert not rig.bus[11].torque and rig.bus[12].torque
    rig.pose = rig.pose.replace({"joint2": 0.3})  # on screen; not taught, so kept
    state = rig.do(hs.Capture(CaptureTarget.KEY))
    assert state.captured.target is CaptureTarget.KEY
    assert state.captured.pose["joint1"] == pytest.approx(0.785, abs=0.01)
    assert state.captured.pose["joint2"] == pytest.approx(0.3)


def two_key_animation(arm, forever=False):
    timeline = Timeline(arm.tree).add_pose(0.0, arm.named_pose("rest")).add_pose(
        1.0, arm.named_pose("home"))
    loop = Loop.infinite() if forever else Loop.once()
    return Animation("arm.yaml", timeline, loop)


def test_play_on_the_bus_reports_the_driver_statistics():
    rig = Rig(spawn=lambda work: work())  # inline: virtual time runs it to the end at once
    try:
        connected(rig)
        rig.state = apply_hardware(rig.state, hs.PlayOnBus())
        state = rig.frame(two_key_animation(rig.arm))
        assert not state.playing and state.fault is None
        assert any(line.startswith("phases") for line in state.stats)
        assert any(line.startswith("rate") for line in state.stats)
        rest = rig.arm.named_pose("rest")
        assert state.measured["joint2"] == pytest.approx(rest["joint2"], abs=0.05)
    finally:
        rig.session.close()


def test_stop_halts_playback_on_the_bus():
    rig = Rig()
    try:
        connected(rig)
        rig.state = apply_hardware(rig.state, hs.PlayOnBus())
        state = rig.frame(two_key_animation(rig.arm, forever=True))
        assert state.playing
        run = rig.session.bus_run
        for _ in range(5000):  # the run checks its motion for collisions before its first tick
            if run.progress is not None or run.done.is_set():
                break
            run.done.wait(0.001)
        state = rig.do(hs.Stop())
        assert rig.session.bus_run is None or rig.session.bus_run.done.wait(5.0)
        for _ in range(3):
            state = rig.frame()
        assert not state.playing
        assert any("emergency stop" in line for line in state.stats), state.stats[-2:]
    finally:
        rig.session.close()


def test_commands_need_a_connection(rig):
    for command in (hs.ToggleLive(), hs.SetTorque(True), hs.Teach(), hs.PlayOnBus(),
                    hs.Capture(CaptureTarget.LIBRARY)):
        state = apply_hardware(HardwareState(), command)
        assert state.effects == () and "connect" in state.message


def test_disconnect_releases_the_simulated_port(rig):
    connected(rig)
    state = rig.do(hs.ToggleConnect())
    assert state.status is LinkStatus.DISCONNECTED and rig.session.link is None
    import robopose.sim as sim

    assert not [n for n in sim.registry.names() if n.startswith(f"ui-test-{id(rig.ports)}")]
    assert replace(state, message="") == replace(HardwareState(ports=state.ports),
                                                 check=state.check, message="")


def test_playback_on_the_bus_refuses_a_motion_over_the_caps(rig):
    connected(rig)
    arm = rig.arm
    rest = arm.named_pose("rest")
    fast = Animation("arm.yaml", Timeline(arm.tree).add_pose(0.0, rest).add_pose(
        0.1, rest.replace({"joint1": 1.5})))
    rig.state = apply_hardware(rig.state, hs.PlayOnBus())
    state = rig.frame(fast)
    assert not state.playing and rig.session.bus_run is None
    assert "pre-flight" in state.message and "Ctrl+R" in state.message


def test_a_structure_edit_while_live_stops_streaming(rig):
    from robopose.model import JointTree

    connected(rig)
    rig.do(hs.ToggleLive())
    for _ in range(3):
        rig.frame()
    tree = rig.arm.tree
    gone = {"gripper"} | {j.name for j in tree.joints  # and its followers (mimic joints)
                          if j.mimic is not None and j.mimic.joint == "gripper"}
    smaller = JointTree([j for j in tree.joints if j.name not in gone],
                        [e for e in tree.effectors if e.joint not in gone])
    sent = rig.goal_ticks()
    rig.pose = smaller.zero_pose()
    state = rig.frame()
    assert not state.live and "structure changed" in state.message
    assert rig.goal_ticks() == sent


def test_live_mode_stops_short_of_the_table_and_says_why(rig):
    from robopose.collision import CollisionChecker

    checker = CollisionChecker(rig.arm.tree, rig.arm.collision)
    connected(rig)
    rig.do(hs.ToggleLive())
    for _ in range(120):
        rig.frame()
    rig.pose = rig.arm.named_pose("home").replace({"joint2": 1.2, "joint3": 0.3})  # in the table
    assert checker.clearance(rig.pose) < 0
    for _ in range(300):
        state = rig.frame()
        assert checker.clearance(state.commanded) > 0
    assert "holding at the last collision-free pose" in state.message and "floor" in state.message
    held = rig.goal_ticks()
    rig.frame()
    assert rig.goal_ticks() == held  # it keeps streaming the held pose
    rig.pose = rig.arm.named_pose("rest")
    for _ in range(300):
        state = rig.frame()
    assert state.message == "live mode: following again"
    assert state.commanded.q == pytest.approx(rig.pose.q, abs=1e-3)


def test_playback_on_the_bus_refuses_a_straight_line_the_arm_cannot_follow(rig, tmp_path):
    from tests.ui.test_timeline_lines import unreachable_line

    connected(rig)
    goals = [rig.ports.bus[i].get("Goal Position") for i in rig.session.link.ids]
    rig.state = apply_hardware(rig.state, hs.PlayOnBus())
    state = rig.frame(unreachable_line(tmp_path))
    assert not state.playing and rig.session.bus_run is None
    assert state.message.startswith("pre-flight: ") and "leaves the reachable space" in state.message
    assert [rig.ports.bus[i].get("Goal Position") for i in rig.session.link.ids] == goals
