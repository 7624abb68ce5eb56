"""The hardware panel's state and commands: plain frozen data, no pygame and no I/O.

A command changes what the panel shows and queues a bus effect (:mod:`robopose.ui.effects`);
the runner hands them to :class:`~robopose.ui.hardware.session.HardwareSession`, which talks to the bus
through :mod:`robopose.drivers` (its streamer, player and link: one safety path) and reports
back the next state. Stopping is the exception that cannot wait: :class:`Stop` clears live
mode in the state at once, and the session holds the arm in the same frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from enum import Enum
from typing import get_args

from robopose.drivers import Recording
from robopose.model import Pose
from robopose.ui import effects as fx
from robopose.ui.effects import BusEffect, CaptureTarget
from robopose.ui.hardware.calibration_state import CalibrationPanel, CalStep, idle

SIM_PORT = "sim://"  # the simulated bus the editor builds for the arm
STOP_SIZE = (128, 38)  # [px] the STOP button
RECORD_TOLERANCES = (0.25, 0.5, 1.0, 2.0)  # [° for revolute joints, mm for prismatic ones]


class SidePage(Enum):
    """What the editor's side panel shows."""

    POSE = "pose"  # joints, targets, library
    HARDWARE = "hardware"


def stop_button_rect(viewport: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
    """Where the STOP button sits: the viewport's top-left corner (x, y, width, height) [px]."""
    vx, vy, _, _ = viewport
    return (vx + 10, vy + 10, *STOP_SIZE)


def in_rect(rect: tuple[int, int, int, int], x: float, y: float) -> bool:
    rx, ry, rw, rh = rect
    return rx <= x < rx + rw and ry <= y < ry + rh


class LinkStatus(Enum):
    DISCONNECTED = "not connected"
    CONNECTED = "connected"
    FAULTED = "stopped by a fault"


@dataclass(frozen=True)
class ServoRow:
    """One servo as last read: position [rad or m], temperature [°C], load [% of max torque]
    or current [mA] (``load_unit`` says which), hardware error names, torque on."""

    id: int
    joint: str
    model: str
    position: float | None = None
    temperature: float | None = None
    load: float | None = None
    load_unit: str = "%"
    errors: tuple[str, ...] = ()
    torque: bool = False


@dataclass(frozen=True)
class Captured:
    """A measured pose the editor should store: in the library, or as a key at the playhead."""

    pose: Pose
    target: CaptureTarget


@dataclass(frozen=True)
class HardwareState:
    """Everything the hardware panel shows. ``check`` is the connect check in plain words;
    ``fault`` names the servo and the reason when the driver stopped the arm; ``stats`` are
    the driver's statistics of the last run on the bus; ``settling`` is true while live mode's
    soft start brings the arm to the screen (the playback on screen waits for it)."""

    port: str = SIM_PORT
    ports: tuple[str, ...] = (SIM_PORT,)
    status: LinkStatus = LinkStatus.DISCONNECTED
    check: tuple[str, ...] = ()
    servos: tuple[ServoRow, ...] = ()
    live: bool = False
    settling: bool = False
    taught: tuple[str, ...] = ()  # joints released for teaching
    playing: bool = False  # the animation runs on the bus
    play_time: float | None = None  # [s] into the animation on the bus, as the driver reports
    progress: str = ""
    fault: str | None = None
    stats: tuple[str, ...] = ()
    measured: Pose | None = None
    commanded: Pose | None = None
    clamps: int = 0
    effects: tuple[BusEffect, ...] = ()  # bus work for the runner, gathered by the spine
    captured: Captured | None = None
    message: str = ""
    recording: bool = False  # the measured motion is being recorded
    record_samples: int = 0
    record_seconds: float = 0.0  # [s] recorded so far
    record_tolerance: float = 0.5  # [° revolute, mm prismatic] of the reduction to keys
    recorded: Recording | None = None  # a recording that ended, for the timeline to take
    calibration: CalibrationPanel = field(default_factory=CalibrationPanel)

    @property
    def connected(self) -> bool:
        return self.status is not LinkStatus.DISCONNECTED

    def torque_of(self, joint: str) -> bool:
        return any(r.torque for r in self.servos if r.joint == joint)


# -- commands --------------------------------------------------------------------------------


@dataclass(frozen=True)
class SelectPort:
    offset: int = 1  # through ``ports``


@dataclass(frozen=True)
class RefreshPorts:
    pass


@dataclass(frozen=True)
class ToggleConnect:
    pass


@dataclass(frozen=True)
class SetTorque:
    on: bool
    joints: tuple[str, ...] | None = None  # None: every servo


@dataclass(frozen=True)
class ToggleLive:
    pass


@dataclass(frozen=True)
class Teach:
    joints: tuple[str, ...] | None = None  # None: every servo


@dataclass(frozen=True)
class Capture:
    target: CaptureTarget


@dataclass(frozen=True)
class PlayOnBus:
    pass


@dataclass(frozen=True)
class ToggleRecord:
    """Record the measured motion (in teach or live mode), or end the recording: its keys go
    onto the timeline."""


@dataclass(frozen=True)
class CycleRecordTolerance:
    """The next tolerance of :data:`RECORD_TOLERANCES` for the reduction to keys."""


@dataclass(frozen=True)
class Stop:
    """Stop the arm now: live mode off, playback on the bus halted, the servos hold."""


HardwareCommand = (
    SelectPort | RefreshPorts | ToggleConnect | SetTorque | ToggleLive | Teach | Capture
    | PlayOnBus | ToggleRecord | CycleRecordTolerance | Stop
)
HARDWARE_COMMANDS = get_args(HardwareCommand)


def _ask(state: HardwareState, effect: BusEffect, message: str = "") -> HardwareState:
    return replace(state, effects=(*state.effects, effect), message=message or state.message)


def _needs_link(state: HardwareState) -> HardwareState | None:
    if state.status is LinkStatus.DISCONNECTED:
        return replace(state, message="connect first (F10)")
    return None


def select_port(state: HardwareState, offset: int) -> HardwareState:
    if state.connected:
        return replace(state, message="disconnect before choosing another port")
    ports = state.ports or (SIM_PORT,)
    k = ports.index(state.port) if state.port in ports else 0
    port = ports[(k + offset) % len(ports)]
    return replace(state, port=port, message=f"port {port}")


def toggle_connect(state: HardwareState) -> HardwareState:
    if state.connected:
        return _ask(state, fx.Disconnect(), "disconnecting ...")
    return _ask(replace(state, fault=None, check=()), fx.Connect(state.port),
                f"connecting to {state.port} ...")


def set_torque(state: HardwareState, on: bool, joints: tuple[str, ...] | None) -> HardwareState:
    return _needs_link(state) or _ask(state, fx.Torque(on, joints))


def toggle_live(state: HardwareState) -> HardwareState:
    if state.live:
        return _ask(replace(state, live=False), fx.Live(False), "live off")
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    if state.playing:
        return replace(state, message="the animation is playing on the bus; stop it first")
    return _ask(state, fx.Live(True), "live: the arm follows the screen")


def teach(state: HardwareState, joints: tuple[str, ...] | None) -> HardwareState:
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    return _ask(replace(state, live=False), fx.ReleaseServos(joints))


def capture(state: HardwareState, target: CaptureTarget) -> HardwareState:
    return _needs_link(state) or _ask(state, fx.CaptureMeasured(target))


def play_on_bus(state: HardwareState) -> HardwareState:
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    if state.playing:
        return replace(state, message="already playing on the bus")
    if state.recording:
        return replace(state, message="recording: end it first (F9)")
    return _ask(replace(state, live=False), fx.PlayOnServos())


def toggle_record(state: HardwareState) -> HardwareState:
    if state.recording:
        return _ask(state, fx.RecordMotion(False))
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    if state.playing:
        return replace(state, message="the animation is playing on the bus; stop it first")
    limp = any(not r.torque for r in state.servos)
    if not (state.live or state.taught or limp):
        return replace(state, message="record in teach mode (Ctrl+U, Ctrl+Shift+U) or live "
                       "mode (Ctrl+L)")
    return _ask(state, fx.RecordMotion(True))


def cycle_record_tolerance(state: HardwareState) -> HardwareState:
    later = [t for t in RECORD_TOLERANCES if t > state.record_tolerance]
    tolerance = later[0] if later else RECORD_TOLERANCES[0]
    return replace(state, record_tolerance=tolerance,
                   message=f"recording tolerance {tolerance:g}° ({tolerance:g} mm prismatic)")


def stop(state: HardwareState) -> HardwareState:
    """Live off and playback halted in the state now; the session holds the arm this frame.
    A calibration going is cancelled (torque as it was, nothing written)."""
    if state.calibration.active and state.calibration.step is not CalStep.WRITING:
        state = _ask(replace(state, calibration=idle(state.calibration)),
                     fx.Calibrate(fx.CalibrationAction.CANCEL))
    return _ask(replace(state, live=False), fx.Hold(), "STOP: the arm holds")


def apply_hardware(state: HardwareState, command: HardwareCommand) -> HardwareState:
    """The hardware panel's state after ``command`` (its bus work queued as effects)."""
    if state.calibration.active and not isinstance(command, (Stop, RefreshPorts, SelectPort)):
        return replace(state, message="calibrating: finish or cancel it (Esc) first")
    match command:
        case SelectPort(offset):
            return select_port(state, offset)
        case RefreshPorts():
            return _ask(state, fx.ListPorts())
        case ToggleConnect():
            return toggle_connect(state)
        case SetTorque(on, joints):
            return set_torque(state, on, joints)
        case ToggleLive():
            return toggle_live(state)
        case Teach(joints):
            return teach(state, joints)
        case Capture(target):
            return capture(state, target)
        case PlayOnBus():
            return play_on_bus(state)
        case ToggleRecord():
            return toggle_record(state)
        case CycleRecordTolerance():
            return cycle_record_tolerance(state)
        case Stop():
            return stop(state)
    raise TypeError(f"not a hardware command: {command!r}")


@dataclass(frozen=True)
class HardwareOptions:
    """Live-mode settings: ``rate_hz`` [Hz] is the editor's frame rate (the streamer's step cap
    is per nominal tick, and the playback on screen advances at most one tick per frame while
    live); ``watchdog_s`` [s] stops the servos when frames stall that long;
    ``poll_s`` [s] between status reads of one servo; ``transition_speed`` ∈ (0, 1] scales the
    caps of the soft start into live mode and of playback's soft start and stop."""

    rate_hz: float = 60.0
    watchdog_s: float = 0.5
    poll_s: float = 0.1
    transition_speed: float = 0.5
    play_rate_hz: float = 100.0  # [Hz] playback on the bus runs on its own paced thread
