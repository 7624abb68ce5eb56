"""Playback on the bus from the editor: the driver's player on a thread, progress, stop."""

import threading

import pytest

from robopose.drivers import ArmLink, DynamixelBus
from robopose.motion import Animation, Timeline
from robopose.sim import BusTime
from robopose.ui.hardware.playback import BusRun
from robopose.ui.hardware.state import HardwareOptions, HardwareState

from .timeline_support import SimPorts, omx_arm


@pytest.fixture
def rig():
    arm = omx_arm()
    ports = SimPorts(arm)
    lease = ports("sim://")
    link = ArmLink(arm, DynamixelBus(lease.url, arm.bus.baudrate, arm.bus.protocol,
                                     latency_timer_ms=0.5)).connect()
    yield arm, link, ports.bus
    link.close()
    lease.release()


def wave(arm):
    rest = arm.named_pose("rest")
    return Animation("arm.yaml", Timeline(arm.tree).add_pose(0.0, rest).add_pose(
        1.0, rest.replace({"joint1": 0.5})))


def test_an_inline_run_ends_with_the_driver_statistics(rig):
    arm, link, bus = rig
    run = BusRun(link, wave(arm), HardwareOptions(), BusTime(bus), lambda work: work())
    state, finished, fault = run.poll(HardwareState(playing=True))
    assert finished and fault is None and not state.playing
    assert state.stats[0].startswith("phases") and "animation" in state.stats[0]
    assert state.measured["joint1"] == pytest.approx(arm.named_pose("rest")["joint1"], abs=0.02)


def _goals(bus, link):
    return [bus[i].get("Goal Position") for i in link.ids]


def test_a_stop_before_the_thread_runs_is_kept(rig):
    arm, link, bus = rig
    pending = []
    run = BusRun(link, wave(arm), HardwareOptions(), BusTime(bus), pending.append)
    held = _goals(bus, link)
    run.stop()  # pressed before the thread got going
    pending[0]()
    state, finished, fault = run.poll(HardwareState(playing=True))
    assert finished and fault is None
    assert run.report.refused and run.report.halted and run.report.stream.ticks == 0
    assert _goals(bus, link) == held
    assert any("nothing moved" in line for line in state.stats)
    assert state.message == "stopped before the playback began; the arm did not move"


class StopAt:
    """The bus's virtual clock; once it passes ``at`` [s] it runs ``stop`` on another thread
    (as the editor's STOP does) and notes the servos' goals and positions right after."""

    def __init__(self, bus, link, at: float) -> None:
        self.time, self.bus, self.link, self.at = BusTime(bus), bus, link, at
        self.stop = None
        self.seen = {}

    def now(self) -> float:
        return self.time.now()

    def sleep_until(self, t: float) -> None:
        self.time.sleep_until(t)
        if t >= self.at and not self.seen:
            stopper = threading.Thread(target=self.stop)
            stopper.start()
            stopper.join()
            self.seen = {"goals": _goals(self.bus, self.link),
                         "presents": [self.bus[i].get("Present Position") for i in self.link.ids]}


def test_a_stop_from_another_thread_during_the_run_holds(rig):
    arm, link, bus = rig
    pending = []
    clock = StopAt(bus, link, bus.time + 0.8)
    run = BusRun(link, wave(arm), HardwareOptions(), clock, pending.append)
    clock.stop = run.stop
    pending[0]()
    state, finished, fault = run.poll(HardwareState(playing=True))
    assert finished and fault is None and run.report.halted and not run.report.refused
    assert clock.seen["goals"] == clock.seen["presents"]  # the stop sent Goal := Present
    assert _goals(bus, link) == clock.seen["goals"]  # and nothing was sent after it
    assert state.message == "played on the bus (stopped)"


def test_a_run_refused_for_a_collision_says_so_in_the_status_line(rig):
    arm, link, bus = rig
    home = arm.named_pose("home")
    down = Animation("arm.yaml", Timeline(arm.tree).add_pose(0.0, home).add_pose(
        2.0, home.replace(joint2=1.2, joint3=0.3)))  # the gripper through the table
    held = _goals(bus, link)
    run = BusRun(link, down, HardwareOptions(), BusTime(bus), lambda work: work())
    state, finished, fault = run.poll(HardwareState(playing=True))
    assert finished and fault is None and run.report.collision is not None
    assert state.message.startswith("refused: ") and "floor" in state.message
    assert state.message.endswith("; the arm did not move") and _goals(bus, link) == held
