"""The editor's commands: one union of small frozen dataclasses, no pygame.

A command is what the user asked for (``Nudge(+1)``, ``Undo()``), a pointer action in window
pixels (``Press(x, y, button)``) or an outcome the runner reports back (``Saved``, ``Failed``,
``HardwareReport``, ``CapturedPose``). The panels' own commands live beside their state
(:mod:`robopose.ui.timeline.commands`, :mod:`robopose.ui.timeline.files`,
:mod:`robopose.ui.hardware.state`); :data:`Command` is the union of all of them, and
:func:`robopose.ui.spine.apply` the one function that applies any of them. The panels
(:mod:`robopose.ui.panels`) make them from pygame events; tests build them directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import get_args

from robopose.model import Pose
from robopose.motion import Animation
from robopose.ui.chrome.commands import ChromeCommand
from robopose.ui.document import AimPreset, Document
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.effects import CaptureTarget
from robopose.ui.hardware.calibration_state import CalibrationCommand
from robopose.ui.hardware.state import HardwareCommand, HardwareState
from robopose.ui.state import EntryPurpose
from robopose.ui.timeline.commands import TimelineCommand
from robopose.ui.timeline.files import FileCommand


class Button(Enum):
    LEFT = 1
    MIDDLE = 2
    RIGHT = 3


# -- pointer ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Press:
    x: float
    y: float
    button: Button = Button.LEFT
    shift: bool = False


@dataclass(frozen=True)
class Motion:
    x: float
    y: float


@dataclass(frozen=True)
class Release:
    x: float
    y: float
    button: Button = Button.LEFT


@dataclass(frozen=True)
class DoubleClick:
    x: float
    y: float
    button: Button = Button.LEFT


@dataclass(frozen=True)
class Wheel:
    x: float
    y: float
    steps: float  # > 0 zooms in


# -- posing and solving ----------------------------------------------------------------------


@dataclass(frozen=True)
class SelectJoint:
    offset: int = 1


@dataclass(frozen=True)
class Nudge:
    steps: int = 1
    large: bool = False


@dataclass(frozen=True)
class SetJoint:
    name: str
    value: float  # [rad or m]


@dataclass(frozen=True)
class SolveStep:
    pass


@dataclass(frozen=True)
class SolveFull:
    pass


@dataclass(frozen=True)
class ToggleAvoidance:
    """Solve targets clear of collisions, or not."""


@dataclass(frozen=True)
class RemoveSelectedTarget:
    pass


@dataclass(frozen=True)
class CycleTargetEffector:
    """Give the selected target to the next (``offset`` 1) or previous (−1) free effector."""

    offset: int = 1


@dataclass(frozen=True)
class ScaleWeight:
    factor: float


@dataclass(frozen=True)
class AimTarget:
    """The selected target asks for its effector's axis along a preset direction."""

    preset: AimPreset


# -- view ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SetView:
    preset: ViewPreset


@dataclass(frozen=True)
class FitView:
    pass


@dataclass(frozen=True)
class Resize:
    width: int
    height: int


# -- text entry and questions ----------------------------------------------------------------


@dataclass(frozen=True)
class BeginEntry:
    purpose: EntryPurpose


@dataclass(frozen=True)
class EntryInput:
    text: str


@dataclass(frozen=True)
class EntryBackspace:
    pass


@dataclass(frozen=True)
class EntryCommit:
    pass


@dataclass(frozen=True)
class Answer:
    yes: bool


@dataclass(frozen=True)
class Cancel:
    """Escape: leave the entry, the question, the help or the drag, whichever is open."""


# -- history, files, session -----------------------------------------------------------------


@dataclass(frozen=True)
class Undo:
    pass


@dataclass(frozen=True)
class Redo:
    pass


@dataclass(frozen=True)
class ToggleHelp:
    pass


@dataclass(frozen=True)
class RequestQuit:
    pass


@dataclass(frozen=True)
class SaveAndQuit:
    """The quit prompt's first answer: save the arm and the animation, then quit."""


@dataclass(frozen=True)
class Save:
    pass


@dataclass(frozen=True)
class Saved:
    """Reported by the app after a save: the arm as written (``source`` set)."""

    doc: Document


@dataclass(frozen=True)
class Failed:
    """Reported by the app when file I/O failed."""

    message: str


@dataclass(frozen=True)
class Tick:
    """Time passed; ``now`` [s] on the app's clock (drives the autosave)."""

    now: float


@dataclass(frozen=True)
class OfferRestore:
    """The app found a recovery file at start: ask whether to restore ``doc`` (and the unsaved
    ``animation`` it kept, if any)."""

    doc: Document
    animation: Animation | None = None


# -- pose library and structure --------------------------------------------------------------


@dataclass(frozen=True)
class LibrarySelect:
    offset: int = 1


@dataclass(frozen=True)
class LibraryApply:
    pass


@dataclass(frozen=True)
class LibraryDelete:
    pass


@dataclass(frozen=True)
class MirrorPose:
    pass


@dataclass(frozen=True)
class AddChildJoint:
    pass


@dataclass(frozen=True)
class RemoveSelectedJoint:
    pass


@dataclass(frozen=True)
class CycleKind:
    pass


# -- the panels, with what only the editor's state knows -------------------------------------


@dataclass(frozen=True)
class KeyFromPose:
    """A key frame at the playhead from the pose on screen."""


@dataclass(frozen=True)
class KeyFromLibrary:
    """A key frame at the playhead from the selected library pose."""


@dataclass(frozen=True)
class CopyPose:
    """The pose on screen onto the clipboard, as a config's ``poses:`` entry holds it."""


@dataclass(frozen=True)
class PastePose:
    """The pose on the clipboard onto the arm (an undo step); read by the runner first."""


@dataclass(frozen=True)
class TeachSelected:
    every: bool = False  # all servos instead of the selected joint


@dataclass(frozen=True)
class TorqueSelected:
    """Torque of the selected joint's servo on if it is off, else off."""


@dataclass(frozen=True)
class ToggleSidePage:
    pass


# -- outcomes the runner reports -------------------------------------------------------------


@dataclass(frozen=True)
class HardwareReport:
    """The hardware panel as the bus left it this frame (status, servos, measured pose)."""

    hardware: HardwareState


@dataclass(frozen=True)
class Copied:
    """The clipboard took ``what``; ``shared``: the system's clipboard (else only this
    editor's own, where the system has none)."""

    what: str
    shared: bool


@dataclass(frozen=True)
class Pasted:
    """The clipboard's text (``None``: it holds none)."""

    text: str | None


@dataclass(frozen=True)
class CapturedPose:
    """A measured pose to keep: as a key frame at the playhead, or in the pose library."""

    pose: Pose
    target: CaptureTarget


EditorCommand = (
    Press | Motion | Release | DoubleClick | Wheel | SelectJoint | Nudge | SetJoint | SolveStep
    | SolveFull | ToggleAvoidance | RemoveSelectedTarget | ScaleWeight | SetView | FitView
    | Resize | BeginEntry | EntryInput | EntryBackspace | EntryCommit | Answer | Cancel | Undo
    | Redo | ToggleHelp | RequestQuit | SaveAndQuit | Save | Saved | Failed | Tick | OfferRestore
    | LibrarySelect | LibraryApply | LibraryDelete | MirrorPose | AddChildJoint
    | RemoveSelectedJoint | CycleKind | KeyFromPose | KeyFromLibrary | TeachSelected
    | TorqueSelected | ToggleSidePage | HardwareReport | CapturedPose | CycleTargetEffector
    | CopyPose | PastePose | Copied | Pasted | AimTarget
)
Command = EditorCommand | TimelineCommand | FileCommand | HardwareCommand | CalibrationCommand | ChromeCommand

EDITOR_COMMANDS = get_args(EditorCommand)
