"""Playback on the bus from the editor: the driver's player on a thread, progress, stop."""

import pytest

from robopose.drivers import ArmLink, DynamixelBus
from robopose.motion import Animation, Timeline
from robopose.sim import BusTime
from robopose.ui.hardware_playback import BusRun
from robopose.ui.hardware_state import HardwareOptions, HardwareState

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


def test_a_stop_before_the_thread_runs_is_kept(rig):
    arm, link, bus = rig
    pending = []
    run = BusRun(link, wave(arm), HardwareOptions(), BusTime(bus), pending.append)
    run.stop()  # pressed before the thread got going
    pending[0]()
    state, finished, fault = run.poll(HardwareState(playing=True))
    assert finished and fault is None
    assert any("emergency stop" in line for line in state.stats)
