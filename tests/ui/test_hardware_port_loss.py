"""The hardware panel when its port goes away: live, idle or playing on the bus, the
connection ends with a message naming the port, and nothing more is sent to it."""

from __future__ import annotations

import errno
import os
from functools import partial

import pytest

from robopose.drivers import open_live_follower
from robopose.sim import BusTime, SimBus, VirtualClock
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.ports import PortLease, follow_ports
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import HardwareState, LinkStatus, apply_hardware
from tests.drivers.scripted_port import scripted

from .timeline_support import omx_arm

FRAME = 1.0 / 60.0


class LosingRig:
    """A hardware session on a scripted port in front of a simulated bus in virtual time."""

    def __init__(self, **session_options) -> None:
        self.arm = omx_arm()
        rest = self.arm.named_pose("rest").clip(self.arm.tree).as_dict()
        self.bus = SimBus.from_arm(self.arm, joint_values=rest, clock=VirtualClock())
        self.fail_at: int | None = None  # the request at which the cable goes
        self.url, self.script = scripted(self._answer)
        connect = follow_ports(partial(open_live_follower, clock=BusTime(self.bus)),
                               lambda port: PortLease(self.url, 0.5))
        self.session = HardwareSession(self.arm, connect, list_ports=lambda: [],
                                       **session_options)
        self.state = HardwareState(port="/dev/ttyUSB7")
        self.now = 0.0
        self.pose = self.arm.named_pose("rest")

    def _answer(self, request: bytes) -> bytes:
        if len(self.script.requests) == self.fail_at:
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        return self.bus.transact(request, self.arm.bus.baudrate).reply_bytes

    def do(self, command):
        self.state = apply_hardware(self.state, command)
        return self.frame()

    def frame(self):
        if self.session.bus_run is None:
            self.bus.advance_to(self.now)
        self.state = self.session.run(self.state, self.pose, self.now)
        self.now += FRAME
        return self.state

    def pull_the_cable(self) -> int:
        """From now on every port operation fails; returns the operations so far."""
        self.script.fail = OSError(errno.EIO, os.strerror(errno.EIO))
        return self.script.operations


@pytest.fixture
def rig():
    r = LosingRig()
    yield r
    r.session.close()


def _check_lost(rig, state, touched: int) -> None:
    assert state.status is LinkStatus.DISCONNECTED and not state.live
    assert state.message.startswith(f"stopped: port {rig.url!r} lost: Input/output error")
    assert rig.session.link is None
    for _ in range(5):
        state = rig.frame()
    assert rig.script.operations == touched + 1  # the failing operation, then nothing


def test_a_port_lost_while_live_ends_the_connection_with_its_name(rig):
    assert rig.do(hs.ToggleConnect()).status is LinkStatus.CONNECTED
    rig.do(hs.ToggleLive())
    rig.pose = rig.pose.replace({"joint1": 0.3})
    for _ in range(20):
        rig.frame()
    assert rig.state.live
    touched = rig.pull_the_cable()
    _check_lost(rig, rig.frame(), touched)


def test_a_port_lost_while_idle_ends_the_connection_too(rig):
    assert rig.do(hs.ToggleConnect()).status is LinkStatus.CONNECTED
    for _ in range(3):
        rig.frame()
    touched = rig.pull_the_cable()
    state = rig.state
    for _ in range(40):  # the polls notice it
        state = rig.frame()
        if state.status is not LinkStatus.CONNECTED:
            break
    _check_lost(rig, state, touched)


def test_a_port_lost_while_playing_on_the_bus_keeps_the_statistics():
    from robopose.motion import Animation, Keyframe, Loop, PartialPose, Timeline

    rig = LosingRig(spawn=lambda work: work())  # the run plays at once, in virtual time
    try:
        assert rig.do(hs.ToggleConnect()).status is LinkStatus.CONNECTED
        rest = rig.arm.named_pose("rest").clip(rig.arm.tree).as_dict()
        away = {**rest, "joint1": rest["joint1"] + 0.4}
        keys = [Keyframe(t, PartialPose(rig.arm.tree, pose), "smooth")
                for t, pose in ((0.0, rest), (2.0, away), (4.0, rest))]
        animation = Animation("arm.yaml", Timeline(rig.arm.tree, keys), Loop(count=1))
        rig.fail_at = len(rig.script.requests) + 300  # well into the animation
        rig.state = apply_hardware(rig.state, hs.PlayOnBus())
        rig.state = rig.session.run(rig.state, rig.pose, rig.now, animation)
        state = rig.frame()
        assert state.status is LinkStatus.DISCONNECTED and not state.playing
        assert state.message.startswith(f"stopped: port {rig.url!r} lost: Input/output error")
        assert any(line.startswith("rate ") for line in state.stats)
        assert any(line.startswith("FAULT     port") for line in state.stats)
    finally:
        rig.session.close()
