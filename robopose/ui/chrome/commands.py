"""The chrome's commands (menus, context menu, the library list's pointer actions): small
frozen dataclasses, no pygame. :data:`ChromeCommand` joins the editor's one union."""

from __future__ import annotations

from dataclasses import dataclass
from typing import get_args


@dataclass(frozen=True)
class OpenMenu:
    """Open the menu ``index`` of the menu table (closing any other popup)."""

    index: int


@dataclass(frozen=True)
class ClosePopups:
    """Close the open menu or context menu."""


@dataclass(frozen=True)
class HighlightEntry:
    """Light entry ``index`` of the open menu (or context menu) for Enter, as the arrow keys
    move it."""

    index: int


@dataclass(frozen=True)
class LibraryChoose:
    """Select library pose ``index`` (of the config's poses, then the animation's)."""

    index: int


@dataclass(frozen=True)
class OpenPoseMenu:
    """Open the context menu of library pose ``index`` at (``x``, ``y``) [px, window]."""

    index: int
    x: float
    y: float


@dataclass(frozen=True)
class ApplyMirrored:
    """Put the selected library pose on the arm mirrored (the config's mirror map): one undo
    step."""


@dataclass(frozen=True)
class LibraryDragStart:
    """A press on library pose ``index`` at (``x``, ``y``) [px]: it may become a drag."""

    index: int
    x: float
    y: float


@dataclass(frozen=True)
class LibraryDragMove:
    x: float
    y: float


@dataclass(frozen=True)
class LibraryDragEnd:
    """The dragged pose was let go (what the drop does comes as its own commands)."""


ChromeCommand = (
    OpenMenu | ClosePopups | HighlightEntry | LibraryChoose | OpenPoseMenu | ApplyMirrored | LibraryDragStart
    | LibraryDragMove | LibraryDragEnd
)
CHROME_COMMANDS = get_args(ChromeCommand)
