"""Where the chrome sits [px, window], for drawing and for hit-testing alike (no pygame).

The menu bar and the toolbar are laid along the top of the 3D viewport, right of the STOP
button (which stays in the viewport's corner, topmost), as a 3D program's header is: the
viewport keeps its size and its coordinates, and a press on the bars' empty part still orbits.
"""

from __future__ import annotations

from dataclasses import dataclass

from robopose.ui.chrome.menu_table import Menu
from robopose.ui.chrome.menus import MENUS, TOOLBAR
from robopose.ui.chrome.state import ChromeState, Item, ItemKind
from robopose.ui.hardware.state import stop_button_rect
from robopose.ui.state import EditorState

Rect = tuple[int, int, int, int]

CHAR_PX = 8.5  # [px] room per character of the chrome's 17 px text
BAR_HEIGHT = 24  # [px] the menu bar's row
TOOL_HEIGHT = 26  # [px] the toolbar's row
ENTRY_HEIGHT = 24  # [px] a menu entry
MIN_ENTRY_HEIGHT = 17  # [px] a menu entry squeezed into a small window
SEPARATOR_HEIGHT = 9  # [px]
MENU_WIDTH = 360  # [px] a drop-down menu
CONTEXT_WIDTH = 190  # [px] the library pose's context menu

# The library pose's context menu: its entries, in order.
CONTEXT_ENTRIES = ("Apply", "Apply mirrored", "Key at the playhead", "Rename...", "Delete")


@dataclass(frozen=True)
class Band:
    """The chrome's origin: x where the bars start, y of the menu bar, the right edge."""

    x: int
    y: int
    right: int


def band(state: EditorState) -> Band:
    vx, vy, vw, _ = state.layout.viewport
    sx, _, sw, _ = stop_button_rect(state.layout.viewport)
    return Band(sx + sw + 12, vy + 6, vx + vw - 8)


def _width(text: str) -> int:
    return int(16 + CHAR_PX * len(text))


def title_rects(state: EditorState, menus: tuple[Menu, ...] = MENUS) -> list[Rect]:
    b = band(state)
    out, x = [], b.x
    for menu in menus:
        w = _width(menu.title)
        out.append((x, b.y, w, BAR_HEIGHT))
        x += w
    return out


def bar_rect(state: EditorState) -> Rect:
    """The menu bar's row, as far as its titles reach."""
    titles = title_rects(state)
    x0, y, _, h = titles[0]
    x1 = titles[-1][0] + titles[-1][2]
    return (x0, y, x1 - x0, h)


def tool_rects(state: EditorState) -> list[Rect]:
    b = band(state)
    out, x = [], b.x
    y = b.y + BAR_HEIGHT + 4
    for label, _ in TOOLBAR:
        w = _width(label) + 6
        out.append((x, y, w, TOOL_HEIGHT))
        x += w + 4
    return out


def entry_rects(state: EditorState, index: int) -> list[Rect | None]:
    """The open menu ``index``'s rows (None for a separator), under its title."""
    tx, ty, _, th = title_rects(state)[index]
    x = min(tx, state.layout.width - MENU_WIDTH - 4)
    y = ty + th + 2
    entries = MENUS[index].entries
    rows = sum(e is not None for e in entries)
    room = state.layout.height - y - 8 - SEPARATOR_HEIGHT * (len(entries) - rows)
    height = max(MIN_ENTRY_HEIGHT, min(ENTRY_HEIGHT, room // max(rows, 1)))  # a small window
    out: list[Rect | None] = []
    for entry in entries:
        if entry is None:
            out.append(None)
            y += SEPARATOR_HEIGHT
        else:
            out.append((x, y, MENU_WIDTH, height))
            y += height
    return out


def menu_rect(state: EditorState, index: int) -> Rect:
    rows = [r for r in entry_rects(state, index) if r is not None]
    x, y0 = rows[0][0], rows[0][1]
    bottom = rows[-1][1] + rows[-1][3]
    return (x - 4, y0 - 4, MENU_WIDTH + 8, bottom - y0 + 8)


def context_rects(state: EditorState, x: float, y: float) -> list[Rect]:
    """The context menu's rows, opened at (x, y), kept inside the window."""
    height = ENTRY_HEIGHT * len(CONTEXT_ENTRIES)
    x0 = int(min(x, state.layout.width - CONTEXT_WIDTH - 4))
    y0 = int(min(y, state.layout.height - height - 4))
    return [(x0, y0 + k * ENTRY_HEIGHT, CONTEXT_WIDTH, ENTRY_HEIGHT)
            for k in range(len(CONTEXT_ENTRIES))]


def _inside(rect: Rect | None, x: float, y: float) -> bool:
    if rect is None:
        return False
    rx, ry, rw, rh = rect
    return rx <= x < rx + rw and ry <= y < ry + rh


def item_at(state: EditorState, chrome: ChromeState, x: float, y: float) -> Item | None:
    """The chrome item at (x, y): an open popup's rows first, then the titles, the tools."""
    if chrome.context is not None:
        rows = context_rects(state, chrome.context.x, chrome.context.y)
        for k, rect in enumerate(rows):
            if _inside(rect, x, y):
                return Item(ItemKind.CONTEXT_ENTRY, k)
    if chrome.open_menu is not None:
        for k, row in enumerate(entry_rects(state, chrome.open_menu)):
            if _inside(row, x, y):
                return Item(ItemKind.MENU_ENTRY, k)
    for k, rect in enumerate(title_rects(state)):
        if _inside(rect, x, y):
            return Item(ItemKind.MENU_TITLE, k)
    for k, rect in enumerate(tool_rects(state)):
        if _inside(rect, x, y):
            return Item(ItemKind.TOOL, k)
    return None
