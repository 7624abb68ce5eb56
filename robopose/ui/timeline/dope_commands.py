"""The dope sheet's, curves view's and transport's commands: small frozen dataclasses applied by
:func:`robopose.ui.timeline.dope_edit.apply_sheet`. Pointer commands carry the sheet's layout
and positions in window pixels; times are [s]. Every edit is one step on the timeline's undo."""

from __future__ import annotations

from dataclasses import dataclass
from typing import get_args

from robopose.ui.timeline.dope_layout import SheetLayout

# -- showing ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class ToggleSheet:
    """Show or hide the dope sheet (and the curves view beside it)."""


@dataclass(frozen=True)
class ToggleCurves:
    """Show or hide the curves view beside the dope sheet."""


@dataclass(frozen=True)
class ToggleDerivatives:
    """Show or hide velocity and acceleration against the servo caps in the curves view."""


@dataclass(frozen=True)
class ToggleGroup:
    """Fold or unfold the rows below ``joint`` (a branch of the joint tree)."""

    joint: str


@dataclass(frozen=True)
class FocusSheet:
    """The dope sheet takes (or loses) the keyboard: copy, cut, paste, duplicate act on keys
    while it has it, on the pose otherwise."""

    focused: bool


# -- the pointer -----------------------------------------------------------------------------


@dataclass(frozen=True)
class SheetPress:
    """A press on the sheet at (x, y) [px]: on a key selects it (``shift``: toggles it in
    the selection) and starts moving the selection; on empty rows starts a box; on the ruler
    scrubs; ``middle`` pans the time axis. ``joints`` are the ones the curves view shows."""

    x: float
    y: float
    layout: SheetLayout
    shift: bool = False
    alt: bool = False
    middle: bool = False
    joints: tuple[str, ...] = ()


@dataclass(frozen=True)
class SheetMotion:
    """The pointer moved to (x, y) [px] during a sheet drag; ``alt`` turns snapping off."""

    x: float
    y: float
    layout: SheetLayout
    alt: bool = False


@dataclass(frozen=True)
class SheetRelease:
    """The drag on the sheet ends (one undo step when keys moved)."""


@dataclass(frozen=True)
class SheetWheel:
    """Wheel over the sheet at x [px]: zoom the time axis about x (``steps`` > 0 zooms in),
    or with ``pan`` scroll it by ``steps`` tenths of the shown span."""

    x: float
    steps: float
    layout: SheetLayout
    pan: bool = False


@dataclass(frozen=True)
class FrameAll:
    """Show the whole animation on the time axis again (zoom and pan reset)."""


# -- keys ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SelectAllKeys:
    """Select every key (again: select none)."""


@dataclass(frozen=True)
class CopyKeys:
    """Copy the selected keys (their times relative to the earliest)."""


@dataclass(frozen=True)
class CutKeys:
    """Copy the selected keys and delete them."""


@dataclass(frozen=True)
class PasteKeys:
    """Paste the copied keys from the playhead on (joining keys already at those times)."""


@dataclass(frozen=True)
class DuplicateKeys:
    """Copy the selected keys and paste them right after the selection (the copy is selected,
    ready to drag)."""


@dataclass(frozen=True)
class DeleteKeys:
    """Delete the selected keys (a key frame left with no joint set goes)."""


@dataclass(frozen=True)
class CycleTangent:
    """The selected keys' tangents to the next mode: auto-clamped (the default: cannot
    overshoot), aligned, free, vector."""


# -- markers ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class AddMarker:
    """A named marker at the playhead (named m1, m2, ...; rename it with F8)."""


@dataclass(frozen=True)
class RenameMarker:
    """Rename the marker nearest the playhead to ``name``."""

    name: str


@dataclass(frozen=True)
class DeleteMarker:
    """Delete the marker nearest the playhead."""


# -- the transport ---------------------------------------------------------------------------


@dataclass(frozen=True)
class StepFrame:
    """Move the playhead ``frames`` frames (1/30 s each) and pause."""

    frames: int


@dataclass(frozen=True)
class SetRangePoint:
    """Set the play range's (``loop``: the loop range's) in point (``out``: out point) at the
    playhead."""

    loop: bool = False
    out: bool = False


@dataclass(frozen=True)
class ClearRanges:
    """Clear the play range and the loop range (the whole animation plays)."""


SheetCommand = (
    ToggleSheet | ToggleCurves | ToggleDerivatives | ToggleGroup | FocusSheet | SheetPress
    | SheetMotion | SheetRelease | SheetWheel | FrameAll | SelectAllKeys | CopyKeys | CutKeys
    | PasteKeys | DuplicateKeys | DeleteKeys | CycleTangent | AddMarker | RenameMarker | DeleteMarker
    | StepFrame | SetRangePoint | ClearRanges
)
SHEET_COMMANDS = get_args(SheetCommand)
