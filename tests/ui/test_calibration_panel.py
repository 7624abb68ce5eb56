"""The hardware panel's calibration through the editor's real loop, on a simulated bus whose
servos are turned by hand: the guided steps write a config that measures back the poses it was
calibrated in, comments kept; Esc mid-way writes nothing and leaves torque as it was; a joint
that did not move keeps its step; adopt on LeRobot-calibrated servos makes the arm read the
right angles; clear asks first."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace
from pathlib import Path

import pygame
import pytest

import robopose.sim as sim
from robopose.config import load_arm
from robopose.config.config_edits import DELETE, set_config_values
from robopose.drivers import ArmLink, DynamixelBus, open_live_follower
from robopose.model import JointKind
from robopose.ui.app import run
from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.effects import Connect
from robopose.ui.hardware.calibration_state import CalibrationPanel, CalStep, Span
from robopose.ui.hardware.ports import PortLease, follow_ports
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import HardwareState, LinkStatus, SidePage
from robopose.ui.hardware.view import hardware_panel_layout
from robopose.ui.runner import Runner
from robopose.ui.state import initial_state
from tests.drivers.calibration_arms import comment_lines, copy_config, truth_for
from tests.ui.timeline_support import omx_arm

from .loop_support import FakeClock

_names = itertools.count()
CTRL = pygame.KMOD_CTRL


def key(k, mod=0):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode="", scancode=0))


def typed(text):
    pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


class Rig:
    """The editor on ``path``'s arm, its hardware panel connected (at the first frame) to one
    simulated bus that stays the same over reconnects, as a real arm on a port does."""

    def __init__(self, path: Path, sim_bus: sim.SimBus | None = None, connect: bool = True,
                 save_to: Path | None = None):
        self.path = path
        self.arm = load_arm(path)
        self.sim_bus = sim_bus if sim_bus is not None else sim.SimBus.from_arm(self.arm)
        self.name = f"ui-calibrate-{next(_names)}"
        self.url = sim.register(self.name, self.sim_bus)
        self.connects = 0

        def resolve(port: str) -> PortLease:
            self.connects += 1
            return PortLease(self.url, 0.5)

        session = HardwareSession(self.arm, follow_ports(open_live_follower, resolve))
        state = initial_state(self.arm, save_to or path)
        hardware = HardwareState(effects=(Connect("sim://"),) if connect else ())
        self.state = replace(state, hardware=hardware, side=SidePage.HARDWARE)
        self.runner = Runner(session)

    def drive(self, frames):
        """Run the loop for ``frames`` (callables or None, one per frame); the states each
        frame began with, and the last."""
        seen = []

        def script(k, s):
            seen.append(s)
            if k < len(frames) and frames[k] is not None:
                frames[k]()

        result = run(self.state, max_frames=len(frames) + 1, clock=FakeClock(), fps=None,
                     before_frame=script, runner=self.runner)
        return seen, result.state

    def turn(self, truth, values):
        with self.sim_bus.lock:
            for joint, q in values.items():
                self.sim_bus[truth.specs[joint].id].turn_by_hand(truth.ticks(joint, q))

    def read(self, arm):
        link = ArmLink(arm, DynamixelBus(self.url, arm.bus.baudrate, arm.bus.protocol)).connect()
        try:
            return dict(zip([s.joint for s in link.servos], link.read_present()))
        finally:
            link.close()

    def close(self):
        sim.unregister(self.name)


def _uncalibrated(name, folder):
    """A bundled config with its offsets and directions taken out."""
    path = copy_config(name, folder)
    arm = load_arm(path)
    set_config_values(path, {("servos", s.joint, key): DELETE
                             for s in arm.servos for key in ("offset", "direction")})
    return path


@pytest.fixture
def uncalibrated(tmp_path):
    """The OpenMANIPULATOR-X (Protocol 2.0) uncalibrated."""
    return _uncalibrated("openmanipulator_x.yaml", tmp_path)


def _steps(rig, truth, moves, margin="1"):
    """The frames of a whole calibration: Ctrl+K, the margin typed, the zero pose, each joint
    through ``moves`` (joint → values, one per frame), a start pose, a nudge, Enter each."""
    arm = rig.arm
    start = {s.joint: 0.1 * truth.span(s.joint)[0] for s in arm.servos}
    nudged = {j: q + 0.2 for j, q in start.items()
              if arm.tree.joint(j).kind is JointKind.REVOLUTE}
    frames = [None, lambda: key(pygame.K_k, CTRL), lambda: key(pygame.K_BACKSPACE)]
    frames += [lambda ch=ch: key(getattr(pygame, f"K_{ch}")) for ch in margin]
    frames += [lambda: rig.turn(truth, {s.joint: 0.0 for s in arm.servos}),
               lambda: key(pygame.K_RETURN)]
    for joint, values in moves.items():
        frames += [lambda joint=joint, q=q: rig.turn(truth, {joint: q}) for q in values]
    frames += [lambda: rig.turn(truth, start), lambda: key(pygame.K_RETURN),
               lambda: rig.turn(truth, nudged), lambda: key(pygame.K_RETURN)]
    return frames, {**start, **nudged}, nudged


@pytest.mark.parametrize("config", ["openmanipulator_x.yaml", "phantomx_pincher.yaml"])
def test_the_panel_calibrates_and_the_config_measures_back_its_poses(config, tmp_path):
    """On both protocols: the PhantomX Pincher's AX-12A servos speak Protocol 1.0."""
    uncalibrated = _uncalibrated(config, tmp_path)
    before = uncalibrated.read_text()
    rig = Rig(uncalibrated)
    truth = truth_for(rig.arm, seed=11)
    try:
        moves = {s.joint: truth.span(s.joint) for s in rig.arm.servos}
        frames, pose, nudged = _steps(rig, truth, moves, margin="1")
        seen, end = rig.drive(frames + [None] * 3)
        steps = [s.hardware.calibration.step for s in seen]
        assert CalStep.ZERO in steps and CalStep.RANGE in steps and CalStep.DIRECTION in steps
        ranged = next(s for s in seen if s.hardware.calibration.spans
                      and s.hardware.calibration.step is CalStep.RANGE)
        assert "Step 2 of 3" in ranged.hardware.calibration.step.value
        assert all(torque is False for s in seen if s.hardware.calibration.active
                   for torque in (r.torque for r in s.hardware.servos))
        direction = next(s for s in seen if s.hardware.calibration.step is CalStep.DIRECTION)
        assert "right-hand rule" in " ".join(w for _, w in direction.hardware.calibration.senses)

        report = end.hardware.calibration.report  # the panel says what changed, per joint
        assert report[0] == f"calibration written into {uncalibrated}:"
        for spec in rig.arm.servos:
            assert any(line.startswith(f"{spec.joint}: offset 0 -> ") for line in report)
            assert any(line.startswith(f"{spec.joint}: limits ") for line in report)
        kept = [s.joint for s in rig.arm.servos if s.joint not in nudged]  # slides not nudged
        assert report[-1] == f"did not move, direction kept: {', '.join(kept)}"
        assert comment_lines(uncalibrated.read_text()) == comment_lines(before)
        calibrated = load_arm(uncalibrated)
        assert end.doc.arm == calibrated and not end.dirty and end.history.undo
        assert end.hardware.status is LinkStatus.CONNECTED and rig.connects == 2
        read = rig.read(calibrated)
        for spec in calibrated.servos:
            tick = spec.servo_model.rad_per_tick / spec.ratio
            assert read[spec.joint] == pytest.approx(pose[spec.joint], abs=tick), spec.joint
            if spec.joint in nudged:
                assert spec.direction == truth.specs[spec.joint].direction
            low, high = truth.span(spec.joint)
            lo, hi = spec.limits
            margin = math.radians(1) / spec.ratio  # the typed margin, 1°
            # each end pulled in by the margin, the zero pose kept inside
            assert lo == pytest.approx(min(low + margin, 0.0), abs=tick + 1e-4), spec.joint
            assert hi == pytest.approx(max(high - margin, 0.0), abs=tick + 1e-4), spec.joint
    finally:
        rig.close()


def test_esc_mid_way_writes_nothing_and_leaves_torque_as_it_was(uncalibrated):
    before = uncalibrated.read_text()
    rig = Rig(uncalibrated)
    truth = truth_for(rig.arm, seed=3)
    rig.sim_bus[14].set("Torque Enable", 1)
    rig.sim_bus[12].set("Torque Enable", 0)
    torque = {s.id: s.torque for s in rig.sim_bus.servos}
    assert torque[14] and not torque[12]
    try:
        first = rig.arm.servos[0].joint
        during = []
        seen, end = rig.drive([
            None, lambda: key(pygame.K_k, CTRL), lambda: key(pygame.K_RETURN),
            lambda: rig.turn(truth, {first: truth.span(first)[0]}),
            lambda: (during.append(rig.sim_bus[14].torque), key(pygame.K_ESCAPE)), None])
        assert seen[4].hardware.calibration.step is CalStep.RANGE and during == [False]
        assert not end.hardware.calibration.active and "cancelled" in end.message
        assert uncalibrated.read_text() == before and end.doc.arm == rig.arm
        assert {s.id: s.torque for s in rig.sim_bus.servos} == torque
        assert end.hardware.status is LinkStatus.CONNECTED
    finally:
        rig.close()


def test_a_joint_that_did_not_move_keeps_the_step_and_is_named(uncalibrated):
    before = uncalibrated.read_text()
    rig = Rig(uncalibrated)
    truth = truth_for(rig.arm, seed=5)
    try:
        still = rig.arm.servos[1].joint
        moves = {s.joint: truth.span(s.joint) for s in rig.arm.servos if s.joint != still}
        frames = [None, lambda: key(pygame.K_k, CTRL),
                  lambda: rig.turn(truth, {s.joint: 0.0 for s in rig.arm.servos}),
                  lambda: key(pygame.K_RETURN)]
        frames += [lambda joint=joint, q=q: rig.turn(truth, {joint: q})
                   for joint, values in moves.items() for q in values]
        frames += [lambda: key(pygame.K_RETURN), None]
        _, end = rig.drive(frames)
        panel = end.hardware.calibration
        assert panel.step is CalStep.RANGE and still in panel.error
        assert all(j not in panel.error for j in moves)
        assert still in end.message and uncalibrated.read_text() == before
    finally:
        rig.close()


# -- servos calibrated elsewhere -------------------------------------------------------------

KOCH_MIDDLE = {"shoulder_pan": 0.1, "shoulder_lift": -0.6, "elbow_flex": 0.6, "wrist_flex": 0.2,
               "wrist_roll": 0.0, "gripper": 0.5}  # the pose held at LeRobot's homing [rad]
KOCH_POSE = {"shoulder_pan": 0.8, "shoulder_lift": 0.3, "elbow_flex": -0.2, "wrist_flex": 0.4,
             "wrist_roll": 0.5, "gripper": 0.0}
REVERSED = ("elbow_flex",)


def _shaft(spec, q):
    """The servo's shaft position [ticks] at joint value q through the config as written."""
    m = spec.servo_model
    return round(m.zero_tick + (spec.direction * spec.ratio * q + spec.offset) / m.rad_per_tick)


def _pose_by_hand(sim_bus, arm, values):
    """Turn the shafts to ``values``, whatever the servos' registers make them read (Present
    Position = shaft + Homing Offset, mirrored as 4096 - shaft + Homing Offset when reversed)."""
    for spec in arm.servos:
        servo = sim_bus[spec.id]
        shaft, homing = _shaft(spec, values[spec.joint]), servo.get("Homing Offset")
        servo.turn_by_hand(4096 - shaft + homing if servo.get("Drive Mode") & 1 else shaft + homing)


def _lerobot(sim_bus, arm):
    """The servos as lerobot-calibrate leaves a Koch follower: extended position mode
    (current-based position for the gripper), the middle pose reading 2047, the elbow reversed."""
    for spec in arm.servos:
        servo = sim_bus[spec.id]
        servo.set("Operating Mode", 5 if spec.joint == "gripper" else 4)
        shaft = _shaft(spec, KOCH_MIDDLE[spec.joint])
        if spec.joint in REVERSED:
            servo.set("Drive Mode", 1)
            servo.set("Homing Offset", 2047 - (4096 - shaft))
        else:
            servo.set("Homing Offset", 2047 - shaft)
    _pose_by_hand(sim_bus, arm, KOCH_MIDDLE)


@pytest.fixture
def koch(tmp_path):
    path = copy_config("koch_v1_1.yaml", tmp_path)
    arm = load_arm(path)
    sim_bus = sim.SimBus.from_arm(arm)
    _lerobot(sim_bus, arm)
    return path, arm, sim_bus


def test_adopt_takes_lerobot_servo_calibration_and_the_arm_reads_the_right_angles(koch):
    path, arm, sim_bus = koch
    before = path.read_text()
    homing = {s.id: s.get("Homing Offset") for s in sim_bus.servos}
    rig = Rig(path, sim_bus)
    try:
        # the person then poses the limp arm; the panel polls what it reads
        seen, end = rig.drive([None, lambda: key(pygame.K_k, CTRL | pygame.KMOD_SHIFT), None,
                               None, lambda: _pose_by_hand(sim_bus, arm, KOCH_POSE)]
                              + [None] * 12)
        assert seen[1].hardware.status is LinkStatus.DISCONNECTED  # the connect check refused
        assert any("Homing Offset" in line for line in seen[1].hardware.check)
        assert end.hardware.status is LinkStatus.CONNECTED
        assert end.hardware.calibration.report[0] == f"adopted servo calibration written into {path}:"
        assert comment_lines(path.read_text()) == comment_lines(before)
        adopted = load_arm(path)
        assert end.doc.arm == adopted
        assert {s.id: s.get("Homing Offset") for s in sim_bus.servos} == homing  # kept
        assert adopted.servo("elbow_flex").registers.reverse
        assert adopted.servo("shoulder_pan").registers.homing_offset == homing[1]
        assert seen[4].hardware.status is LinkStatus.CONNECTED
        read = rig.read(adopted)
        for spec in arm.servos:
            tick = spec.servo_model.rad_per_tick / spec.ratio
            assert read[spec.joint] == pytest.approx(KOCH_POSE[spec.joint], abs=tick)
            assert end.hardware.measured[spec.joint] == pytest.approx(KOCH_POSE[spec.joint],
                                                                      abs=tick)
    finally:
        rig.close()


def test_clear_asks_first_then_zeroes_the_registers_into_the_config(koch):
    """Each joint reads after the clear what it read through the servo's own calibration."""
    path, arm, sim_bus = koch
    before = path.read_text()
    _pose_by_hand(sim_bus, arm, KOCH_POSE)
    through_servo = {}
    for spec in arm.servos:
        m = spec.servo_model
        present = sim_bus[spec.id].present_position
        through_servo[spec.joint] = (present - m.zero_tick) * m.rad_per_tick / spec.ratio
    homing = {s.id: s.get("Homing Offset") for s in sim_bus.servos}
    rig = Rig(path, sim_bus)
    kept = []
    try:
        alt = CTRL | pygame.KMOD_ALT
        seen, end = rig.drive([
            None, lambda: key(pygame.K_k, alt), lambda: key(pygame.K_ESCAPE),
            lambda: kept.append({s.id: s.get("Homing Offset") for s in sim_bus.servos}),
            lambda: key(pygame.K_k, alt), lambda: key(pygame.K_RETURN), None, None])
        assert seen[2].hardware.calibration.step is CalStep.CONFIRM_CLEAR
        assert not seen[3].hardware.calibration.active and kept == [homing]  # Esc kept them
        assert seen[5].hardware.calibration.step is CalStep.CONFIRM_CLEAR
        assert all(s.get("Homing Offset") == 0 and not s.get("Drive Mode") & 1
                   for s in sim_bus.servos)
        assert comment_lines(path.read_text()) == comment_lines(before)
        cleared = load_arm(path)
        assert end.hardware.status is LinkStatus.CONNECTED and end.doc.arm == cleared
        assert cleared.servo("elbow_flex").direction == -1
        assert end.hardware.calibration.report[0] == f"cleared servo calibration written into {path}:"
        read = rig.read(cleared)
        for spec in arm.servos:
            tick = spec.servo_model.rad_per_tick / spec.ratio
            assert read[spec.joint] == pytest.approx(through_servo[spec.joint], abs=tick)
    finally:
        rig.close()


def test_an_arm_without_its_own_file_gets_the_calibration_for_the_next_save(koch, tmp_path):
    """A bundled arm or a URDF is saved as a new file: the calibration goes onto the arm in
    the editor, unsaved, and the config it was loaded from is left alone."""
    path, _, sim_bus = koch
    before = path.read_text()
    target = tmp_path / "my_koch.yaml"
    rig = Rig(path, sim_bus, save_to=target)
    try:
        _, end = rig.drive([None, lambda: key(pygame.K_k, CTRL | pygame.KMOD_SHIFT), None, None])
        assert path.read_text() == before and not target.exists()
        assert end.dirty and "Ctrl+S saves it to" in end.hardware.calibration.report[0]
        for spec in end.doc.arm.servos:
            assert spec.registers.homing_offset == sim_bus[spec.id].get("Homing Offset")
        assert end.doc.arm.servo("elbow_flex").registers.reverse
        assert end.hardware.status is LinkStatus.CONNECTED  # the new calibration drives it
    finally:
        rig.close()


def test_unsaved_changes_are_saved_first(uncalibrated):
    before = uncalibrated.read_text()
    rig = Rig(uncalibrated)
    try:
        _, end = rig.drive([None, lambda: key(pygame.K_p), lambda: typed("reach"),
                            lambda: key(pygame.K_RETURN), lambda: key(pygame.K_k, CTRL), None])
        assert "reach" in [name for name, _ in end.library]  # P saved a pose: unsaved
        assert end.dirty and "save them first (Ctrl+S)" in end.message
        assert not end.hardware.calibration.active and uncalibrated.read_text() == before
    finally:
        rig.close()


def test_the_range_step_shows_each_joint_s_range_as_numbers_and_a_bar():
    pygame.init()
    panel = CalibrationPanel(CalStep.RANGE, "2", 2, "OMX", spans=(
        Span("joint1", -math.pi / 2, math.pi / 2, 1.0), Span("joint2", 0.0, 0.0, 0.0)))
    state = HardwareState(status=LinkStatus.CONNECTED, calibration=panel)
    layout = hardware_panel_layout(state, omx_arm().tree, (980, 0, 300, 772), DEFAULT_THEME)
    text = [label.text for label in layout.labels]  # each a line of the panel
    words = " ".join(text)
    assert "Torque is off on 2 servo(s) of OMX: support the arm." in words
    assert "Step 2 of 3: move each joint through its whole range, then Next (Enter)." in words
    bar = next(t for t in text if t.startswith("joint1 -90..+90°")).split()[-1]
    assert bar == "[----=====:=|==----]"  # the range over ±180°, the zero pose, where it is
    assert all(label.rect[0] + label.rect[2] <= 1280 - 12 for label in layout.labels)
    assert next(t for t in text if t.startswith("joint2 ")).endswith("[---------|--------]")


def test_adopt_on_a_port_that_does_not_open_says_so_and_changes_nothing(koch):
    path, _, sim_bus = koch
    before = path.read_text()
    rig = Rig(path, sim_bus, connect=False)
    rig.close()  # the port is gone
    _, end = rig.drive([None, lambda: key(pygame.K_k, CTRL | pygame.KMOD_SHIFT), None])
    assert "calibration stopped" in end.message and not end.hardware.calibration.active
    assert path.read_text() == before and end.hardware.status is LinkStatus.DISCONNECTED
