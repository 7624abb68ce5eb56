"""The dope sheet's and curves view's state: what is selected, shown, copied and dragged.

Plain frozen data, no pygame. A *cell* is one joint's value in one key frame: ``(key index,
joint name)``; a key frame that sets only some joints (a :class:`~robopose.motion.PartialPose`)
has cells on those joints' rows only. Markers are not sheet state: the animation holds them
(:attr:`robopose.motion.Animation.markers`), so its file and its undo history carry them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from robopose.motion import Animation, Interpolation

Cell = tuple[int, str]  # (key frame index, joint name)
FRAME_S = 1.0 / 30.0  # [s] one frame: the grid keys snap to and the transport steps by
MIN_VIEW_SPAN = 0.2  # [s] the most the time axis zooms in
MAX_VIEW_SPAN = 3600.0  # [s] the most it zooms out


@dataclass(frozen=True)
class CopiedKey:
    """One copied cell: ``offset`` [s] after the earliest copied key, the joint, its value
    [rad or m], and the key frame's interpolation and hold [s]."""

    offset: float
    joint: str
    value: float
    interpolation: Interpolation
    hold: float


class SheetDragKind(Enum):
    MOVE = "move"  # selected keys follow the pointer (drawn there; moved on release)
    BOX = "box"  # a selection rectangle
    PAN = "pan"  # the time axis follows the pointer (middle button)
    PLAYHEAD = "playhead"  # scrubbing on the sheet's ruler
    CURVE = "curve"  # a key point in the curves view: time and value
    HANDLE = "handle"  # a tangent handle in the curves view: its slope


@dataclass(frozen=True)
class SheetDrag:
    """A drag on the dope sheet or the curves view: where it started [px] and at what time
    [s], the animation before it (the whole drag is one undo step) and the selection then."""

    kind: SheetDragKind
    x0: float
    y0: float
    t0: float
    before: Animation
    selection: frozenset[Cell] = frozenset()
    x: float = 0.0  # [px] the pointer now
    y: float = 0.0
    anchor: float = 0.0  # [s] the grabbed key's time (what snaps)
    view_start: float = 0.0  # [s] the axis start when a pan began
    value0: float = 0.0  # [rad or m] the grabbed curve key's value
    joint: str = ""  # the curve key's joint
    units_per_px: float = 0.0  # [rad or m / px] the curves view's vertical scale
    additive: bool = False  # a box drag with Shift adds to the selection
    offset: float = 0.0  # [s] how far the moved keys go (applied on release)
    side: int = 0  # a handle: -1 the incoming side, +1 the outgoing one
    px_per_s: float = 0.0  # the curves view's horizontal scale [px/s] (a handle drag)


@dataclass(frozen=True)
class TimeView:
    """The stretch of time the sheet shows: from ``start`` for ``span`` [s]; ``span`` None
    fits the whole animation (the default, until the user zooms or pans)."""

    start: float = 0.0
    span: float | None = None


@dataclass(frozen=True)
class SheetState:
    """The dope sheet and curves view: ``shown`` None means shown when an animation with key
    frames or a file is open; ``focused`` while the sheet was clicked last (then Ctrl+C,
    Ctrl+X, Ctrl+V and Shift+D work on keys, not on the pose)."""

    shown: bool | None = None
    curves: bool = True
    derivatives: bool = False
    focused: bool = False
    selection: frozenset[Cell] = frozenset()
    collapsed: frozenset[str] = frozenset()  # joints whose subtree rows are folded away
    view: TimeView = field(default_factory=TimeView)
    copied: tuple[CopiedKey, ...] = ()
    drag: SheetDrag | None = None
    snapping: bool = True  # the last drag snapped (Alt held turns it off)

    def is_shown(self, has_animation: bool) -> bool:
        return has_animation if self.shown is None else self.shown
