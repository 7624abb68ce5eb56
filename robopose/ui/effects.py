"""The editor's effects: what a command asks to be done outside the state, as one union.

``apply(state, command)`` (:mod:`robopose.ui.spine`) never does I/O: it queues effects on the
state, and the runner (:mod:`robopose.ui.runner`) carries them out once per frame — files, the
bus, rendering — and feeds each outcome back as a command (``Saved``, ``Opened``,
``FileFailed``, ``HardwareReport``, ``Pasted``, ...). Every effect is a small frozen dataclass; the panel
states queue theirs too (the timeline its file work, the hardware panel its bus work), and the
spine gathers them into the editor state's one queue.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from pathlib import Path

from robopose.model import Arm
from robopose.motion import Animation
from robopose.ui.document import Document
from robopose.ui.hardware.calibration_state import CalibrationResult

# -- files -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class WriteArm:
    """Write ``arm`` to ``path`` as an arm config; back as ``Saved`` or ``Failed``."""

    arm: Arm
    path: Path


@dataclass(frozen=True)
class WriteRecovery:
    """Write ``doc`` (and the unsaved ``animation``, if any) to the recovery file ``path``."""

    path: Path
    doc: Document
    animation: Animation | None = None  # ``source``: the file it belongs to, if any


@dataclass(frozen=True)
class DeleteRecovery:
    path: Path


@dataclass(frozen=True)
class ReadAnimation:
    """Read the animation at ``path`` for the arm; back as ``Opened`` or ``FileFailed``."""

    path: Path


@dataclass(frozen=True)
class WriteAnimation:
    """Write ``animation`` to ``path`` atomically; back as ``SavedAnimation`` or ``FileFailed``."""

    animation: Animation
    path: Path


@dataclass(frozen=True)
class WriteRecent:
    """Write the recent-files list ``recent`` to ``path``."""

    path: Path
    recent: tuple[Path, ...]


@dataclass(frozen=True)
class RenderAnimation:
    """Render ``animation`` to PNG frames in ``folder``, a few per frame (``RenderProgress``)."""

    animation: Animation
    folder: Path


# -- the clipboard ---------------------------------------------------------------------------


@dataclass(frozen=True)
class CopyText:
    """Put ``text`` on the clipboard; ``what`` names it for the status line (``pose``);
    back as ``Copied``."""

    text: str
    what: str


@dataclass(frozen=True)
class ReadClipboard:
    """Read the clipboard's text; back as ``Pasted`` (``None``: it holds no text)."""


# -- the bus (the hardware panel) ------------------------------------------------------------


class CaptureTarget(Enum):
    LIBRARY = "library"  # a new pose in the arm's pose library
    KEY = "key"  # a key frame at the playhead


@dataclass(frozen=True)
class ListPorts:
    """List the machine's serial ports."""


@dataclass(frozen=True)
class Connect:
    """Open ``port``, check the servos, connect (nothing moves)."""

    port: str


@dataclass(frozen=True)
class Disconnect:
    pass


@dataclass(frozen=True)
class Torque:
    """Torque ``on`` or off for ``joints`` (None: every servo)."""

    on: bool
    joints: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Live:
    """Live mode ``on`` (the arm follows the screen) or off."""

    on: bool


@dataclass(frozen=True)
class ReleaseServos:
    """Teach: torque off ``joints`` (None: every servo), the others hold."""

    joints: tuple[str, ...] | None = None


@dataclass(frozen=True)
class CaptureMeasured:
    """Read the measured pose into the library or onto the timeline; back as ``Captured``."""

    target: CaptureTarget


@dataclass(frozen=True)
class PlayOnServos:
    """Play the animation on the bus through the driver's player."""


@dataclass(frozen=True)
class RecordMotion:
    """Record the measured motion (``on``) or end the recording; the recording comes back in
    the panel state (``recorded``)."""

    on: bool


@dataclass(frozen=True)
class Hold:
    """Stop: every servo holds where it is, live mode and playback on the bus end. The runner
    carries it out before anything else queued in the same frame."""


class CalibrationAction(Enum):
    BEGIN = "begin"  # the guided steps: torque off, step 1
    NEXT = "next"  # the step is done
    CANCEL = "cancel"  # abort: torque as it was, nothing written
    ADOPT = "adopt"  # the servos' own calibration registers into the config
    CLEAR = "clear"  # zero those registers, their effect into the config


@dataclass(frozen=True)
class Calibrate:
    """A calibration step on the bus (the panel's calibration; ``margin`` [rad of servo
    rotation] pulls measured limits in); back in the panel state, a result as
    ``CalibrationMeasured``."""

    action: CalibrationAction
    margin: float = 0.0


@dataclass(frozen=True)
class WriteCalibration:
    """Write ``result`` into the arm's config ``path`` as targeted edits and load the arm again
    (None: onto ``arm`` in the editor); back as ``CalibrationWritten`` or ``...NotWritten``."""

    path: Path | None
    arm: Arm
    result: CalibrationResult


FileEffect = (WriteArm | WriteRecovery | DeleteRecovery | ReadAnimation | WriteAnimation
              | WriteRecent | RenderAnimation | WriteCalibration)
BusEffect = (ListPorts | Connect | Disconnect | Torque | Live | ReleaseServos | CaptureMeasured
             | PlayOnServos | RecordMotion | Hold | Calibrate)
ClipboardEffect = CopyText | ReadClipboard
Effect = FileEffect | BusEffect | ClipboardEffect

BUS_EFFECTS = (ListPorts, Connect, Disconnect, Torque, Live, ReleaseServos, CaptureMeasured,
               PlayOnServos, RecordMotion, Hold, Calibrate)
