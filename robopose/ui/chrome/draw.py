"""Drawing the chrome: the menu bar, an open menu, the toolbar, the library pose's context
menu, the tooltip and a library pose on its way to the timeline. Reads the state only."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import pygame

from robopose.ui.chrome import layout as cl
from robopose.ui.chrome.menu_table import MenuEntry
from robopose.ui.chrome.menus import MENUS, TOOLBAR
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.style import Theme, mix
from robopose.ui.editor.library import entries
from robopose.ui.editor.panel import drop_time
from robopose.ui.state import EditorState

TEXT = 17  # [px] the chrome's font size
Rect = tuple[int, int, int, int]


@lru_cache(maxsize=8)
def _veil(size: tuple[int, int], colour: tuple[int, int, int], alpha: int) -> pygame.Surface:
    veil = pygame.Surface(size, pygame.SRCALPHA)
    veil.fill((*colour, alpha))
    return veil


def _inside(rect: Rect | None, point: tuple[float, float] | None) -> bool:
    if rect is None or point is None:
        return False
    x, y, w, h = rect
    return x <= point[0] < x + w and y <= point[1] < y + h


def draw_bar(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    """The menu titles over a veil along the viewport's top; the open one lit."""
    bx, by, bw, bh = cl.bar_rect(state)
    surface.blit(_veil((bw, bh), theme.panel, 200), (bx, by))
    pointer = state.chrome.pointer
    for k, (rect, menu) in enumerate(zip(cl.title_rects(state), MENUS)):
        lit = k == state.chrome.open_menu or (_inside(rect, pointer) and not state.chrome.popup)
        if lit:
            pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.3), rect, border_radius=4)
        x, y, w, h = rect
        pr.text(surface, menu.title, (x + w // 2, y + h // 2), TEXT,
                theme.selected if k == state.chrome.open_menu else theme.label, anchor="center")


def draw_toolbar(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    """The toolbar's buttons: dim when disabled, lit while their toggle is on."""
    pointer = state.chrome.pointer
    for rect, (label, entry) in zip(cl.tool_rects(state), TOOLBAR):
        enabled = entry.enabled(state)
        on = entry.on is not None and entry.on(state)
        hovered = enabled and _inside(rect, pointer) and not state.chrome.popup
        fill = mix(theme.panel, theme.selected, 0.45 if on else 0.3 if hovered else 0.1)
        pygame.draw.rect(surface, fill, rect, border_radius=5)
        pygame.draw.rect(surface, theme.panel_edge, rect, 1, border_radius=5)
        x, y, w, h = rect
        shown = "Pause" if label == "Play" and on else label
        pr.text(surface, shown, (x + w // 2, y + h // 2), TEXT,
                theme.label if enabled else mix(theme.panel, theme.text_dim, 0.55),
                anchor="center")


def _lit(state: EditorState, index: int, rect: Rect) -> bool:
    """Whether a popup's row ``index`` is lit: the one the arrow keys chose, else the one under
    the pointer."""
    highlight = state.chrome.highlight
    return index == highlight if highlight is not None else _inside(rect, state.chrome.pointer)


def _entry_row(surface: pygame.Surface, state: EditorState, entry: MenuEntry, rect: Rect,
               theme: Theme, index: int) -> None:
    enabled = entry.enabled(state)
    x, y, w, h = rect
    if enabled and _lit(state, index, rect):
        pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.3), rect, border_radius=3)
    colour = theme.label if enabled else mix(theme.panel, theme.text_dim, 0.55)
    if entry.on is not None and entry.on(state):
        pygame.draw.circle(surface, theme.selected, (x + 12, y + h // 2), 4)  # a toggle: on
    pr.text(surface, entry.label, (x + 24, y + h // 2), TEXT, colour, anchor="midleft")
    pr.text(surface, entry.keys, (x + w - 10, y + h // 2), TEXT - 2, theme.text_dim,
            anchor="midright")


def _popup_frame(surface: pygame.Surface, rect: Rect, theme: Theme) -> None:
    pygame.draw.rect(surface, theme.panel, rect, border_radius=6)
    pygame.draw.rect(surface, theme.panel_edge, rect, 1, border_radius=6)


def draw_open_menu(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    index = state.chrome.open_menu
    if index is None:
        return
    _popup_frame(surface, cl.menu_rect(state, index), theme)
    rows = cl.entry_rects(state, index)
    x0 = rows[0][0] if rows[0] is not None else 0
    y = 0
    for k, (entry, rect) in enumerate(zip(MENUS[index].entries, rows)):
        if entry is None or rect is None:
            pygame.draw.line(surface, theme.panel_edge, (x0 + 8, y + cl.SEPARATOR_HEIGHT // 2),
                             (x0 + cl.MENU_WIDTH - 8, y + cl.SEPARATOR_HEIGHT // 2))
            y += cl.SEPARATOR_HEIGHT
            continue
        _entry_row(surface, state, entry, rect, theme, k)
        y = rect[1] + rect[3]


def draw_context(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    context = state.chrome.context
    if context is None:
        return
    rows = cl.context_rects(state, context.x, context.y)
    x, y, w, _ = rows[0]
    _popup_frame(surface, (x - 4, y - 4, w + 8, rows[-1][1] + rows[-1][3] - y + 8), theme)
    mirror = bool(state.doc.arm.mirror)
    for k, (label, rect) in enumerate(zip(cl.CONTEXT_ENTRIES, rows)):
        enabled = mirror or k != 1
        if enabled and _lit(state, k, rect):
            pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.3), rect, border_radius=3)
        pr.text(surface, label, (rect[0] + 12, rect[1] + rect[3] // 2), TEXT,
                theme.label if enabled else mix(theme.panel, theme.text_dim, 0.55),
                anchor="midleft")


def draw_tooltip(surface: pygame.Surface, state: EditorState, theme: Theme, text: str,
                 near: tuple[float, float]) -> None:
    """``text`` in a box just under and right of ``near`` [px], kept inside the window."""
    rendered = pr.font(TEXT - 1).size(text)
    w, h = rendered[0] + 16, rendered[1] + 8
    x = int(min(near[0] + 12, surface.get_width() - w - 4))
    y = int(min(near[1] + 20, surface.get_height() - h - 4))
    pygame.draw.rect(surface, mix(theme.panel, theme.background, 0.5), (x, y, w, h),
                     border_radius=4)
    pygame.draw.rect(surface, theme.selected, (x, y, w, h), 1, border_radius=4)
    pr.text(surface, text, (x + 8, y + h // 2), TEXT - 1, theme.label, anchor="midleft")


def draw_library_drag(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    """The dragged pose's name under the pointer, and on the strip where it will be keyed."""
    drag = state.chrome.library_drag
    if drag is None or not drag.moved:
        return
    found = entries(state)
    if not 0 <= drag.index < len(found):
        return
    x, y = drag.at
    pr.text(surface, f"key {found[drag.index].name} here", (x + 14, y + 10), TEXT,
            theme.selected, anchor="topleft", halo=theme.background)
    if drop_time(state, x, y) is not None:  # where the key frame will go
        pygame.draw.line(surface, theme.selected, (int(x), int(y) - 30), (int(x), int(y) + 30), 2)


def tool_tip(state: EditorState, rects: Sequence[Rect]) -> tuple[str, Rect] | None:
    """The tooltip for the toolbar button under a rested pointer, with its button's rect."""
    pointer = state.chrome.pointer
    for rect, (_, entry) in zip(rects, TOOLBAR):
        if _inside(rect, pointer):
            tip = f"{entry.label} ({entry.keys})"
            return (tip if entry.enabled(state) else f"{tip}: not now"), rect
    return None
