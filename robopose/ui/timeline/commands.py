"""The timeline panel's commands: small frozen dataclasses, applied by
:func:`robopose.ui.timeline.edit.apply_timeline`. Times are [s]; poses are full poses of the
arm's tree. The dope sheet's commands (:mod:`robopose.ui.timeline.dope_commands`) are part
of the union."""

from __future__ import annotations

from dataclasses import dataclass
from typing import get_args

from robopose.model import Pose
from robopose.motion import Interpolation, PartialPose
from robopose.ui.timeline.dope_commands import SheetCommand
from robopose.ui.timeline.layout import StripLayout


@dataclass(frozen=True)
class AddKey:
    """A key frame at the playhead holding ``pose`` (the current pose on screen)."""

    pose: Pose


@dataclass(frozen=True)
class AddLibraryKey:
    """A key frame at the playhead referring to library pose ``name`` (added to the
    animation's pose library from ``pose`` when it is not there yet)."""

    name: str
    pose: Pose | PartialPose


@dataclass(frozen=True)
class KeyFromInterpolated:
    """A key frame at the playhead from the interpolated pose there (for fine adjustments)."""


@dataclass(frozen=True)
class DeleteKey:
    index: int | None = None  # None: the selected key


@dataclass(frozen=True)
class SelectKey:
    offset: int = 1  # next (+1) / previous (−1) key; the playhead goes to it


@dataclass(frozen=True)
class SetInterpolation:
    interpolation: Interpolation | None = None  # None: the next one in the cycle
    index: int | None = None


@dataclass(frozen=True)
class CycleLine:
    """The segment after a key: joint by joint, then a straight line of each effector in turn."""

    index: int | None = None  # None: the selected key


@dataclass(frozen=True)
class CycleTurn:
    """The straight line after a key: what of its effector's orientation it holds, in turn."""

    index: int | None = None  # None: the selected key


@dataclass(frozen=True)
class SetHold:
    hold: float  # [s]
    index: int | None = None


@dataclass(frozen=True)
class MoveKey:
    index: int
    time: float  # [s]


@dataclass(frozen=True)
class Scrub:
    time: float  # [s]


@dataclass(frozen=True)
class TogglePlay:
    pass


@dataclass(frozen=True)
class ToggleLoop:
    pass


@dataclass(frozen=True)
class ChangeSpeed:
    steps: int  # through :data:`SPEEDS`


@dataclass(frozen=True)
class Advance:
    """``dt`` [s] of wall time passed (the app's frame time)."""

    dt: float


@dataclass(frozen=True)
class ToggleOnion:
    pass


@dataclass(frozen=True)
class Retime:
    """Stretch the segments that exceed a servo cap until the motion fits."""


@dataclass(frozen=True)
class TimelineUndo:
    pass


@dataclass(frozen=True)
class TimelineRedo:
    pass


@dataclass(frozen=True)
class StripPress:
    x: float
    y: float
    layout: StripLayout
    fine: bool = False  # no snapping (shift held)


@dataclass(frozen=True)
class StripMotion:
    x: float
    y: float
    layout: StripLayout
    fine: bool = False


@dataclass(frozen=True)
class StripRelease:
    pass


TimelineCommand = (
    AddKey | AddLibraryKey | KeyFromInterpolated | DeleteKey | SelectKey | SetInterpolation
    | CycleLine | CycleTurn | SetHold | MoveKey | Scrub | TogglePlay | ToggleLoop | ChangeSpeed | Advance
    | ToggleOnion | Retime | TimelineUndo | TimelineRedo | StripPress | StripMotion | StripRelease
    | SheetCommand  # the dope sheet's, the curves view's and the transport's
)
TIMELINE_COMMANDS = get_args(TimelineCommand)
