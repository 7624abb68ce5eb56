"""Playing on the bus (Ctrl+B) through the editor's real loop: the playhead follows the
driver's progress frame by frame, the arm on screen (the commanded pose) with it, and the servo
table shows the measured positions as they change; only then does the run end.

The driver runs on its own thread, as in the editor, against the simulated bus in virtual time
that the test lets advance by one frame's worth before each frame (:class:`SteppedTime`)."""

import threading
from dataclasses import replace

import pygame
import pytest

from robopose.motion import Animation, Timeline
from robopose.ui.app import run
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import LinkStatus
from robopose.ui.runner import Runner
from robopose.ui.state import Layout, initial_state
from tests.ui.timeline_support import OMX_FILE, SimPorts, connector, omx_arm

from .loop_support import FakeClock

FRAME = 1 / 60  # [s]


class SteppedTime:
    """The driver's clock on the latest simulated bus: the playback thread may run up to
    ``allowed`` [s] and then waits; :meth:`step` lets it go one frame further and waits until
    it got there (or ended), so every frame sees the run exactly one frame on."""

    def __init__(self, ports: SimPorts) -> None:
        self.ports = ports
        self.allowed = 0.0
        self.waiting = False
        self.finished = False
        self.cv = threading.Condition()

    def now(self) -> float:
        return self.ports.bus.time if self.ports.buses else 0.0

    def sleep_until(self, t: float) -> None:
        if threading.current_thread() is threading.main_thread():
            self.ports.bus.advance_to(t)  # the editor's own thread never waits
            return
        with self.cv:
            while t > self.allowed:
                self.waiting = True
                self.cv.notify_all()
                assert self.cv.wait(timeout=10), "the test stopped stepping the clock"
            self.waiting = False
        self.ports.bus.advance_to(t)

    def spawn(self, work):
        def body():
            try:
                work()
            finally:
                with self.cv:
                    self.finished = True
                    self.cv.notify_all()

        threading.Thread(target=body, daemon=True).start()

    def step(self, dt: float) -> None:
        with self.cv:
            self.allowed += dt
            self.waiting = False
            self.cv.notify_all()
            assert self.cv.wait_for(lambda: self.waiting or self.finished, timeout=10)


def key(k, mod=0):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=""))


@pytest.fixture
def rig(tmp_path):
    arm = omx_arm()
    rest = arm.named_pose("rest")
    wave = (Timeline(arm.tree).add_pose(0.0, rest)
            .add_pose(1.0, rest.replace({"joint1": 0.6})))
    state = initial_state(arm, tmp_path / "arm.yaml", Layout(1280, 800))
    state = replace(state, timeline=replace(state.timeline, animation=Animation(OMX_FILE, wave)))
    ports = SimPorts(arm)
    time = SteppedTime(ports)
    session = HardwareSession(arm, connector(ports, clock=time), list_ports=lambda: [],
                              spawn=time.spawn)
    return state, Runner(session), time


def test_ctrl_b_moves_the_playhead_the_arm_and_the_table_with_the_driver(rig):
    state, runner, time = rig
    seen = []

    def script(frame, s):
        seen.append(s)
        if frame == 0:
            key(pygame.K_F10)  # connect to sim://
        elif frame == 2:
            key(pygame.K_b, pygame.KMOD_CTRL)
        elif frame > 2 and s.hardware.playing:
            time.step(FRAME)

    result = run(state, max_frames=400, clock=FakeClock(FRAME), fps=None, before_frame=script,
                 runner=runner)
    assert seen[2].hardware.status is LinkStatus.CONNECTED
    playing = [s for s in seen if s.hardware.playing]
    assert len(playing) > 30  # the run took many frames, one driver step each
    heads = [s.timeline.playhead for s in playing]
    assert heads == sorted(heads) and len(set(heads)) > 20  # it moved, never back
    moving = [s for s in playing if s.hardware.play_time is not None]
    for s in moving:
        assert s.timeline.playhead == pytest.approx(min(s.hardware.play_time, 1.0), abs=1e-9)
        assert s.doc.pose == s.timeline.pose_at_playhead().clip(s.tree)  # the commanded arm
    tables = {tuple(r.position for r in s.hardware.servos) for s in moving}
    assert len(tables) > 20  # the servo table follows the measured arm
    joint1 = [dict((r.joint, r.position) for r in s.hardware.servos)["joint1"] for s in moving]
    assert joint1[0] < 0.05 and max(joint1) > 0.5  # measured through the wave (then the
    # soft stop takes the arm back to rest)
    out = result.state
    assert not out.hardware.playing and out.hardware.stats
    assert out.timeline.playhead == pytest.approx(1.0, abs=0.02)
