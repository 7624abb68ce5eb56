"""Recording by hand in the hardware panel, through the real editor loop on sim:// in virtual
time: teach, F9, the servos turned by hand, F9 again; the motion lands on the timeline as one
undo step, within the tolerance. Esc ends a recording keeping it; a lost cable too."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pygame
import pytest

from robopose.drivers.units import joint_to_ticks
from robopose.motion import Animation, Timeline
from robopose.ui import commands as c
from robopose.ui import effects as fx
from robopose.ui.app import run
from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import HardwareState
from robopose.ui.hardware.view import hardware_panel_layout
from robopose.ui.runner import Runner
from robopose.ui.spine import apply
from robopose.ui.state import Layout, initial_state
from robopose.ui.timeline.state import initial_timeline

from .test_hardware_port_loss import LosingRig
from .timeline_support import OMX_FILE, SimPorts, connector, omx_arm

FRAME = 1.0 / 60.0
TOLERANCE = math.radians(0.5)


def key(k, mod=0):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode="", scancode=0))


def hand(t: float) -> dict[str, float]:
    """Where the hand holds joint2 and joint4 ``t`` [s] after the recording started."""
    return {"joint2": -1.2 + 0.8 * (1 - math.cos(min(t, 1.5) * math.pi / 1.5)) / 2,
            "joint4": 0.4 * math.sin(2.0 * t)}


class Rig:
    """The editor on the OpenMANIPULATOR-X, connected to a simulated bus; a two-key animation
    on the timeline."""

    def __init__(self) -> None:
        self.arm = omx_arm()
        rest = self.arm.named_pose("rest")
        self.before_recording = Animation("arm.yaml", Timeline(self.arm.tree).add_pose(0.0, rest)
                                          .add_pose(1.0, rest.replace({"joint1": 0.5})))
        state = initial_state(self.arm, layout=Layout(1280, 800))
        ts = initial_timeline(self.arm, self.before_recording, arm_file=OMX_FILE)
        self.state = replace(state, timeline=ts, hardware=HardwareState(effects=(fx.Connect("sim://"),)),
                             doc=replace(state.doc, pose=rest))
        self.ports = SimPorts(self.arm)
        self.t = 0.0
        self.events: dict[int, list] = {}
        self.started: float | None = None  # [s] the first sample's time
        self.turning = False

    def before(self, k: int, state) -> None:
        self.t = k * FRAME
        if state.hardware.recording and self.started is None:
            self.started = self.t - FRAME  # the frame before took the first sample
            self.turning = True
        if self.ports.buses:
            self.ports.bus.advance_to(self.t)
            if self.turning and state.hardware.recording:
                for joint, q in hand(self.t - self.started).items():
                    spec = self.arm.servo(joint)
                    self.ports.bus[spec.id].turn_by_hand(joint_to_ticks(q, spec, spec.servo_model))
        for action in self.events.get(k, []):
            action()

    def run(self, frames: int, state=None):
        runner = Runner(HardwareSession(self.arm, connector(self.ports)))
        return run(self.state if state is None else state, max_frames=frames, clock=lambda: self.t,
                   fps=None, before_frame=self.before, runner=runner).state


def test_teach_record_by_hand_and_the_motion_lands_on_the_timeline_as_one_undo_step():
    rig = Rig()
    rig.events = {5: [lambda: key(pygame.K_u, pygame.KMOD_CTRL | pygame.KMOD_SHIFT)],
                  8: [lambda: key(pygame.K_F9)],
                  140: [lambda: key(pygame.K_F9)]}
    seen = []
    before = rig.before
    rig.before = lambda k, s: (seen.append(s), before(k, s))
    state = rig.run(150)
    # the panel says it records, how long and how many samples so far
    layout = hardware_panel_layout(seen[70].hardware, rig.arm.tree, (980, 0, 300, 772), DEFAULT_THEME)
    words = " ".join(label.text for label in layout.labels)
    assert f"REC {seen[70].hardware.record_seconds:.1f} s, 62 samples (F9 ends it" in words
    assert not state.hardware.recording and state.hardware.recorded is None
    animation = state.timeline.animation
    assert animation != rig.before_recording and state.timeline.dirty
    assert "joint keys in" in state.message and "Ctrl+Z" in state.message
    duration = animation.duration
    assert duration == pytest.approx(131 * FRAME, abs=2 * FRAME)
    times = np.arange(0.0, duration, FRAME)
    q = animation.timeline.sample_many(times)
    half_tick = math.pi / 4096  # [rad] the servos report whole ticks
    for joint in ("joint2", "joint4"):
        truth = np.array([hand(t)[joint] for t in times])
        error = np.abs(q[:, rig.arm.tree.index(joint)] - truth)
        assert error.max() <= TOLERANCE + half_tick + 1e-9, (joint, error.max())
    keys = animation.timeline.keys
    assert sum("joint1" in k.pose for k in keys) == 2  # a joint that did not move: its two ends
    assert 4 <= sum("joint4" in k.pose for k in keys) < 60
    # Ctrl+Z brings the key frames from before back, Ctrl+Y the recording again
    undone = apply(state, c.Undo())
    assert undone.timeline.animation == rig.before_recording
    assert apply(undone, c.Redo()).timeline.animation == animation


def test_esc_while_recording_holds_the_arm_and_keeps_what_was_recorded():
    rig = Rig()
    rig.events = {5: [lambda: key(pygame.K_u, pygame.KMOD_CTRL | pygame.KMOD_SHIFT)],
                  8: [lambda: key(pygame.K_F9)],
                  70: [lambda: key(pygame.K_ESCAPE)]}
    state = rig.run(80)
    assert not state.hardware.recording
    animation = state.timeline.animation
    assert animation.duration == pytest.approx(61 * FRAME, abs=2 * FRAME)
    assert animation.sample(animation.duration)["joint4"] == pytest.approx(
        hand(animation.duration)["joint4"], abs=TOLERANCE + 0.002)


def test_f9_with_every_servo_holding_says_how_to_record_and_records_nothing():
    rig = Rig()
    rig.events = {5: [lambda: key(pygame.K_t, pygame.KMOD_CTRL)],  # torque on: nothing is limp
                  8: [lambda: key(pygame.K_F9)], 9: [lambda: key(pygame.K_F9, pygame.KMOD_SHIFT)]}
    seen = []
    before = rig.before
    rig.before = lambda k, s: (seen.append(s), before(k, s))
    state = rig.run(12)
    assert all(r.torque for r in state.hardware.servos) and not state.hardware.recording
    assert any("record in teach mode" in s.hardware.message for s in seen)
    assert state.hardware.record_tolerance == 1.0  # Shift+F9: the next tolerance after 0.5
    assert state.timeline.animation == rig.before_recording


def test_a_cable_pulled_while_recording_keeps_the_recording_for_the_timeline():
    rig = LosingRig()
    rig.do(hs.ToggleConnect())
    rig.do(hs.Teach())
    state = rig.do(hs.ToggleRecord())
    assert state.recording
    for k in range(30):
        spec = rig.arm.servo("joint2")
        rig.bus[spec.id].turn_by_hand(joint_to_ticks(-1.2 + 0.02 * k, spec, spec.servo_model))
        state = rig.frame()
    rig.pull_the_cable()
    state = rig.frame()
    assert not state.recording and not state.connected
    assert state.recorded is not None and state.recorded.samples == 31  # one as it started
    assert state.recorded.end.value == "port lost" and rig.url in str(state.recorded.lost)
    editor = initial_state(rig.arm)
    editor = replace(editor, timeline=initial_timeline(rig.arm))
    shown = apply(editor, c.HardwareReport(state))
    assert shown.hardware.recorded is None
    joint2 = shown.timeline.animation.sample(30 * FRAME)["joint2"]
    assert joint2 == pytest.approx(-1.2 + 0.02 * 29, abs=TOLERANCE + 0.002)


def test_recording_while_live_keeps_what_the_arm_did_as_it_followed_the_screen():
    rig = Rig()
    ts = replace(rig.state.timeline, playback=replace(rig.state.timeline.playback, playing=True))
    rig.state = replace(rig.state, timeline=ts,
                        hardware=HardwareState(effects=(fx.Connect("sim://"), fx.Live(True))))
    rig.events = {3: [lambda: key(pygame.K_F9)], 90: [lambda: key(pygame.K_F9)]}
    seen = []
    before = rig.before
    rig.before = lambda k, s: (seen.append(s), before(k, s))
    state = rig.run(92)
    assert seen[10].hardware.live and seen[10].hardware.recording
    assert state.hardware.live and not state.hardware.recording  # live mode goes on
    recorded = state.timeline.animation
    assert recorded.duration == pytest.approx(87 * FRAME, abs=2 * FRAME)
    joint1 = recorded.timeline.sample_many([0.0, recorded.duration])[:, rig.arm.tree.index("joint1")]
    assert joint1[0] < 0.1 and joint1[1] > 0.4  # the arm followed the wave's rise to 0.5 rad
    measured = seen[90].hardware.measured["joint1"]  # the last sample, the frame before F9
    assert joint1[1] == pytest.approx(measured, abs=TOLERANCE + 1e-9)
