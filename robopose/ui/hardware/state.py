"""The hardware panel's state and commands: plain frozen data, no pygame and no I/O.

A command changes what the panel shows and queues a :class:`Request`; the app hands the
requests to :class:`~robopose.ui.hardware.session.HardwareSession`, which talks to the bus
through :mod:`robopose.drivers` (its streamer, player and link: one safety path) and reports
back the next state. Stopping is the exception that cannot wait: :class:`Stop` clears live
mode in the state at once, and the session holds the arm in the same frame.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

from robopose.model import Pose

SIM_PORT = "sim://"  # the simulated bus the editor builds for the arm
STOP_SIZE = (128, 38)  # [px] the STOP button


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


class RequestKind(Enum):
    CONNECT = "connect"
    DISCONNECT = "disconnect"
    LIST_PORTS = "list ports"
    TORQUE = "torque"  # ``joints`` (None: all) on or off (``on``)
    LIVE = "live"  # live mode ``on`` / off
    TEACH = "teach"  # torque off ``joints``, the others hold
    CAPTURE = "capture"  # read the measured pose into ``target``
    PLAY = "play"  # play the animation on the bus
    STOP = "stop"


class CaptureTarget(Enum):
    LIBRARY = "library"  # a new pose in the arm's pose library
    KEY = "key"  # a key frame at the playhead


@dataclass(frozen=True)
class Request:
    kind: RequestKind
    joints: tuple[str, ...] | None = None
    on: bool = True
    target: CaptureTarget | None = None
    port: str | None = None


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
    progress: str = ""
    fault: str | None = None
    stats: tuple[str, ...] = ()
    measured: Pose | None = None
    commanded: Pose | None = None
    clamps: int = 0
    requests: tuple[Request, ...] = ()
    captured: Captured | None = None
    message: str = ""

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
class Stop:
    """Stop the arm now: live mode off, playback on the bus halted, the servos hold."""


HardwareCommand = (
    SelectPort | RefreshPorts | ToggleConnect | SetTorque | ToggleLive | Teach | Capture
    | PlayOnBus | Stop
)


def _ask(state: HardwareState, request: Request, message: str = "") -> HardwareState:
    return replace(state, requests=(*state.requests, request), message=message or state.message)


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
        return _ask(state, Request(RequestKind.DISCONNECT), "disconnecting ...")
    return _ask(replace(state, fault=None, check=()), Request(RequestKind.CONNECT, port=state.port),
                f"connecting to {state.port} ...")


def set_torque(state: HardwareState, on: bool, joints: tuple[str, ...] | None) -> HardwareState:
    return _needs_link(state) or _ask(state, Request(RequestKind.TORQUE, joints, on))


def toggle_live(state: HardwareState) -> HardwareState:
    if state.live:
        return _ask(replace(state, live=False), Request(RequestKind.LIVE, on=False), "live off")
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    if state.playing:
        return replace(state, message="the animation is playing on the bus; stop it first")
    return _ask(state, Request(RequestKind.LIVE, on=True), "live: the arm follows the screen")


def teach(state: HardwareState, joints: tuple[str, ...] | None) -> HardwareState:
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    return _ask(replace(state, live=False), Request(RequestKind.TEACH, joints))


def capture(state: HardwareState, target: CaptureTarget) -> HardwareState:
    return _needs_link(state) or _ask(state, Request(RequestKind.CAPTURE, target=target))


def play_on_bus(state: HardwareState) -> HardwareState:
    blocked = _needs_link(state)
    if blocked is not None:
        return blocked
    if state.playing:
        return replace(state, message="already playing on the bus")
    return _ask(replace(state, live=False), Request(RequestKind.PLAY))


def stop(state: HardwareState) -> HardwareState:
    """Live off and playback halted in the state now; the session holds the arm this frame."""
    return _ask(replace(state, live=False), Request(RequestKind.STOP), "STOP: the arm holds")


_HANDLERS = {
    SelectPort: lambda s, c: select_port(s, c.offset),
    RefreshPorts: lambda s, c: _ask(s, Request(RequestKind.LIST_PORTS)),
    ToggleConnect: lambda s, c: toggle_connect(s),
    SetTorque: lambda s, c: set_torque(s, c.on, c.joints),
    ToggleLive: lambda s, c: toggle_live(s),
    Teach: lambda s, c: teach(s, c.joints),
    Capture: lambda s, c: capture(s, c.target),
    PlayOnBus: lambda s, c: play_on_bus(s),
    Stop: lambda s, c: stop(s),
}


def apply_hardware(state: HardwareState, command: HardwareCommand) -> HardwareState:
    handler = _HANDLERS.get(type(command))
    if handler is None:
        raise TypeError(f"not a hardware command: {command!r}")
    return handler(state, command)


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
