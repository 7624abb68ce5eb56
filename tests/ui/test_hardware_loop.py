"""The real editor loop against sim:// in virtual time: playback with live mode reaches the
simulated servos (never clamped when the motion fits its caps, however slow the frames), the
stop key stops them within one tick, a fault in the sim is named in the state and streaming
stops."""

from dataclasses import replace

import pygame
import pytest

from robopose.config.animation_file import load_animation
from robopose.motion import Animation, Timeline, check
from robopose.ui import effects as fx
from robopose.ui.app import run
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import HardwareState, LinkStatus
from robopose.ui.runner import Runner
from robopose.ui.state import Layout, initial_state
from robopose.ui.timeline.state import initial_timeline

from .timeline_support import OMX_FILE, ROOT, SimPorts, connector, omx_arm

FRAME = 1.0 / 60.0


class Recording(Runner):
    """The runtime, keeping the live stream's clamp counts when the loop closes it."""

    clamps = None

    def close(self) -> None:
        streamer = self.hardware.streamer
        self.clamps = streamer.report().clamps if streamer is not None else None
        super().close()


class Rig:
    """An editor on the OpenMANIPULATOR-X, live on a simulated bus, playing a wave of joint1."""

    def __init__(self, animation: Animation | None = None, frame: float = FRAME) -> None:
        arm = omx_arm()
        rest = arm.named_pose("rest")
        timeline = (Timeline(arm.tree).add_pose(0.0, rest)
                    .add_pose(1.0, rest.replace({"joint1": 0.8}))
                    .add_pose(2.0, rest.replace({"joint1": -0.8})))
        state = initial_state(arm, layout=Layout(1280, 800))
        ts = initial_timeline(arm, animation or Animation("arm.yaml", timeline), arm_file=OMX_FILE)
        ts = replace(ts, playback=replace(ts.playback, playing=True))
        hardware = HardwareState(effects=(fx.Connect("sim://"), fx.Live(True)))
        self.state = replace(state, timeline=ts, hardware=hardware, doc=replace(state.doc,
                                                                                  pose=rest))
        self.ports = SimPorts(arm)
        self.runtime = Recording(HardwareSession(arm, connector(self.ports)))
        self.frame = frame  # [s] of app time per frame
        self.t = 0.0
        self.seen: list[dict] = []  # goal ticks by id, at the start of each frame
        self.settling: list[bool] = []  # whether live mode's soft start ran, before each frame
        self.events: dict[int, list] = {}

    def clock(self) -> float:
        return self.t

    def before(self, k: int, state) -> None:
        self.t = k * self.frame
        self.settling.append(state.hardware.live and state.hardware.settling)
        if self.ports.buses:
            self.ports.bus.advance_to(self.t)
            self.seen.append(self.goals())
        else:
            self.seen.append({})
        for action in self.events.get(k, []):
            action()

    def goals(self) -> dict[int, int]:
        return {s.id: s.get("Goal Position") for s in self.ports.bus.servos}

    def presents(self) -> dict[int, int]:
        return {s.id: s.get("Present Position") for s in self.ports.bus.servos}

    def run(self, frames: int):
        return run(self.state, max_frames=frames, clock=self.clock, fps=None,
                   before_frame=self.before, runner=self.runtime).state

    def clamps(self):
        """The clamps of the live stream that ran to the end, per joint and kind."""
        return self.runtime.clamps


def key(k):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=0, unicode="", scancode=0))


def test_playback_reaches_the_simulated_servos():
    rig = Rig()
    state = rig.run(60)  # one second: the soft start into live mode, then the wave
    assert state.hardware.live and state.hardware.status is LinkStatus.CONNECTED
    waited = sum(rig.settling[1:])  # the playhead waits for the soft start
    assert waited < 10
    assert state.timeline.playhead == pytest.approx((59 - waited) * FRAME, abs=1e-6)
    start = rig.seen[1][11]
    goals = [g[11] for g in rig.seen[2:]]
    assert max(goals) - start > 100  # joint1's servo was sent the wave: > 100 ticks (8.8°)
    assert rig.presents()[11] - start > 50  # and moved
    measured = state.hardware.measured["joint1"]
    assert 0.05 < measured < state.doc.pose["joint1"] + 0.05


def wave():
    return load_animation(ROOT / "examples" / "omx_wave.yaml", omx_arm())


@pytest.mark.parametrize("frame", [FRAME, 1.0 / 24.0])  # the loop's rate, and slow frames
def test_live_playback_within_the_caps_is_never_clamped(frame):
    animation = wave()
    assert check(omx_arm(), animation).ok  # the wave fits its caps (at most 75 % of them)
    rig = Rig(animation, frame)
    rig.state = replace(rig.state, doc=replace(rig.state.doc, pose=animation.first_pose))
    frames = 310
    state = rig.run(frames)
    assert state.hardware.live
    waited = sum(rig.settling)
    assert 60 < waited < 120  # the soft start from rest to home, at half the caps, in ticks
    # then the rise and the first wave, the screen keeping to the driver's ticks
    assert state.timeline.playhead == pytest.approx((frames - 1 - waited) * FRAME, abs=1e-6)
    assert state.timeline.playhead > 3.0
    assert rig.clamps().total == 0, rig.clamps().format()
    assert state.hardware.clamps == 0
    measured, on_screen = state.hardware.measured, state.doc.pose
    assert abs(measured["joint1"] - on_screen["joint1"]) < 0.1  # the arm is with the screen


def test_a_joint_moved_faster_than_its_cap_is_clamped():
    rig = Rig()
    rig.state = replace(rig.state, timeline=replace(
        rig.state.timeline, playback=replace(rig.state.timeline.playback, playing=False)))
    for k in range(30, 45):  # Shift+Right: +10° of the selected joint each frame, 10 rad/s
        rig.events[k] = [lambda: pygame.event.post(pygame.event.Event(
            pygame.KEYDOWN, key=pygame.K_RIGHT, mod=pygame.KMOD_SHIFT, unicode="", scancode=0))]
    state = rig.run(50)
    assert state.hardware.live and not rig.settling[-1]
    clamps = rig.clamps()
    selected = state.selected
    assert clamps.velocity[clamps.joints.index(selected)] > 5
    assert state.hardware.clamps == clamps.total


def test_the_stop_key_stops_the_servos_within_one_tick():
    rig = Rig()
    rig.events[40] = [lambda: key(pygame.K_ESCAPE)]
    state = rig.run(60)
    assert not state.hardware.live
    held = rig.seen[41]  # goals right after the frame that handled the key
    assert all(abs(held[i] - rig_present) <= 3 for i, rig_present in rig.presents().items())
    assert all(g == held for g in rig.seen[41:])  # nothing streamed after the stop
    assert rig.seen[40] != rig.seen[39]  # it was streaming up to the stop
    assert not state.timeline.playback.playing


def test_a_fault_in_the_sim_is_named_and_stops_streaming():
    rig = Rig()
    rig.events[30] = [lambda: rig.ports.bus.raise_hardware_error(13, "overload")]
    state = rig.run(50)
    hw = state.hardware
    assert not hw.live and hw.status is LinkStatus.FAULTED
    assert "servo 13" in hw.fault and "joint3" in hw.fault and "verload" in hw.fault
    after = rig.seen[32]
    assert all(g == after for g in rig.seen[32:])
    assert "servo 13" in state.message or "stopped" in state.message


def test_the_stop_button_is_a_click_away():
    rig = Rig()
    from robopose.ui.hardware.state import stop_button_rect

    x, y, w, h = stop_button_rect(rig.state.layout.viewport)
    rig.events[20] = [lambda: pygame.event.post(pygame.event.Event(
        pygame.MOUSEBUTTONDOWN, pos=(x + w // 2, y + h // 2), button=1))]
    state = rig.run(30)
    assert not state.hardware.live
    assert all(g == rig.seen[21] for g in rig.seen[21:])


@pytest.mark.parametrize("live", [False, True])
def test_a_structure_edit_while_connected_keeps_the_editor_drawing(live):
    # Insert adds a child joint while the servos are polled (or followed): the measured pose is
    # one of the old joints and is no longer drawn on the new tree; the loop goes on.
    rig = Rig()
    if not live:
        rig.state = replace(rig.state, hardware=HardwareState(effects=(fx.Connect("sim://"),)))
        rig.state = replace(rig.state, timeline=replace(
            rig.state.timeline, playback=replace(rig.state.timeline.playback, playing=False)))
    rig.events[30] = [lambda: key(pygame.K_INSERT)]
    state = rig.run(60)
    assert len(state.tree) == len(omx_arm().tree) + 1
    assert state.hardware.status is LinkStatus.CONNECTED and not state.hardware.live
    assert state.hardware.measured is None
    if live:
        assert "structure changed" in state.hardware.message
