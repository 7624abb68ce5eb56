"""The window chrome's state: which menu or context menu is open, where the pointer rests (for
tooltips), and a pose being dragged out of the library. Plain frozen data, no pygame.

Time comes in through the spine's ``Tick(now)``: a tooltip shows once the pointer has rested
on an item for :data:`TOOLTIP_DELAY_S`, measured on the loop's clock, never read here.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

TOOLTIP_DELAY_S = 0.6  # [s] the pointer rests on an item this long before its tooltip shows
DRAG_START_PX = 5.0  # [px] a press on a library pose becomes a drag once moved this far


class ItemKind(Enum):
    """What kind of chrome item the pointer is over."""

    MENU_TITLE = "menu title"
    MENU_ENTRY = "menu entry"
    TOOL = "toolbar button"
    CONTEXT_ENTRY = "context menu entry"


@dataclass(frozen=True)
class Item:
    """One item of the chrome: its kind and index (the menu's, the entry's within the open
    menu, the toolbar button's)."""

    kind: ItemKind
    index: int


@dataclass(frozen=True)
class ContextMenu:
    """The library pose ``index``'s context menu, opened at (``x``, ``y``) [px, window]."""

    index: int
    x: float
    y: float


@dataclass(frozen=True)
class LibraryDrag:
    """Library pose ``index`` pressed at ``start`` [px]; ``at`` is where the pointer is now,
    ``moved`` whether it went past :data:`DRAG_START_PX` (a press that never moved is a click)."""

    index: int
    start: tuple[float, float]
    at: tuple[float, float]
    moved: bool = False


@dataclass(frozen=True)
class ChromeState:
    """The menu bar, the toolbar, the context menu and the tooltips, as far as they remember
    anything between frames."""

    open_menu: int | None = None  # index into the menu table
    highlight: int | None = None  # the entry the arrow keys lit (None: the one under the pointer)
    context: ContextMenu | None = None
    pointer: tuple[float, float] | None = None  # [px] where the pointer last moved to
    rest_since: float | None = None  # [s] loop time it came to rest there (None: next tick)
    now: float = 0.0  # [s] the loop time of the last tick while a tooltip was still to come
    library_drag: LibraryDrag | None = None

    @property
    def popup(self) -> bool:
        """Whether a menu or a context menu is open (they take the pointer)."""
        return self.open_menu is not None or self.context is not None

    @property
    def rested(self) -> bool:
        """Whether the pointer has rested in one place for :data:`TOOLTIP_DELAY_S`, so the
        tooltip of what it rests on shows."""
        return (self.pointer is not None and self.rest_since is not None and not self.popup
                and self.library_drag is None and self.now - self.rest_since >= TOOLTIP_DELAY_S)
