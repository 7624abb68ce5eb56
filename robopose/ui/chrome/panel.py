"""The chrome as panels: the toolbar, and the menu bar with what opens over everything else
(an open menu, the library pose's context menu, tooltips, a pose dragged out of the library).

A menu entry or a toolbar button runs its key chord through the panels it is given (the
window's, see :mod:`robopose.ui.panels`), so it does exactly what its key does. While a menu or
a context menu is open it takes every click: on an entry it runs it, anywhere else it closes
(Esc closes it too, and still stops the arm; the arrows and Enter move through it, any other
key closes it and does what it does).
"""

from __future__ import annotations

from collections.abc import Sequence

import pygame

from robopose.ui import commands as c
from robopose.ui.chrome import commands as cc
from robopose.ui.chrome import draw as cd
from robopose.ui.chrome import layout as cl
from robopose.ui.chrome.menu_table import route_key
from robopose.ui.chrome.menus import MENUS, TOOLBAR
from robopose.ui.chrome.state import ItemKind
from robopose.ui.commands import Command
from robopose.ui.draw.style import Theme
from robopose.ui.editor.view import library_row_at
from robopose.ui.panel import Help, Key, Panel, Pointer, PointerKind, Rect
from robopose.ui.state import EditorState, EntryPurpose

_CLICKS = (PointerKind.PRESS, PointerKind.DOUBLE)
_ARROWS = {pygame.K_UP: -1, pygame.K_DOWN: 1, pygame.K_LEFT: -1, pygame.K_RIGHT: 1}
_ENTER = (pygame.K_RETURN, pygame.K_KP_ENTER)
LIBRARY_TIP = "click: select   double-click: apply   drag onto the timeline: key   right-click: more"


def context_commands(index: int) -> list[Command]:
    """What the library pose's context menu entry ``index`` does (to the selected pose)."""
    table: tuple[Command, ...] = (c.LibraryApply(), cc.ApplyMirrored(), c.KeyFromLibrary(),
                                  c.BeginEntry(EntryPurpose.POSE_RENAME), c.LibraryDelete())
    return [table[index]]


class Toolbar:
    """The frequent actions as buttons along the viewport's top, right of STOP."""

    help: Help = (("rest on a toolbar button", "its tooltip: what it does and its key"),)
    interactive = True

    def __init__(self, panels: Sequence[Panel] = ()) -> None:
        self.panels = tuple(panels)

    def rect(self, state: EditorState) -> Rect | None:
        rects = cl.tool_rects(state)
        x0, y = rects[0][0], rects[0][1]
        return (x0, y, rects[-1][0] + rects[-1][2] - x0, cl.TOOL_HEIGHT)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return None

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        if pointer.kind not in _CLICKS or pointer.button is not c.Button.LEFT:
            return None
        item = cl.item_at(state, state.chrome, pointer.x, pointer.y)
        if item is None or item.kind is not ItemKind.TOOL:
            return None
        return TOOLBAR[item.index][1].commands(state, self.panels)

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        cd.draw_toolbar(surface, state, theme)


class MenuBar:
    """The menu bar; an open menu or context menu; tooltips; the library drag's ghost."""

    help: Help = (("click a menu, then an entry", "run it (each shows its key); Esc closes"),)
    interactive = True

    def __init__(self, panels: Sequence[Panel] = ()) -> None:
        self.panels = tuple(panels)

    def rect(self, state: EditorState) -> Rect | None:
        return cl.bar_rect(state)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        if not state.chrome.popup:
            return None
        if (key.key in _ARROWS or key.key in _ENTER) and not (key.ctrl or key.alt):
            return self._navigate(key.key, state)
        return [cc.ClosePopups(), *route_key(self.panels, key, state)]  # a key closes it, and acts

    def _rows(self, state: EditorState) -> list[tuple[int, list[Command]]]:
        """The open popup's entries that can act now: (index, what choosing it does)."""
        ch = state.chrome
        if ch.context is not None:
            return [(k, context_commands(k)) for k in range(len(cl.CONTEXT_ENTRIES))
                    if k != 1 or state.doc.arm.mirror]
        if ch.open_menu is None:
            return []
        return [(k, entry.commands(state, self.panels))
                for k, entry in enumerate(MENUS[ch.open_menu].entries)
                if entry is not None and entry.enabled(state)]

    def _navigate(self, code: int, state: EditorState) -> list[Command]:
        """Up and Down light the previous / next entry that can act, Left and Right open the
        neighbouring menu, Enter runs the lit entry."""
        ch = state.chrome
        if code in (pygame.K_LEFT, pygame.K_RIGHT):
            if ch.open_menu is None:
                return []
            return [cc.OpenMenu((ch.open_menu + _ARROWS[code]) % len(MENUS))]
        rows = self._rows(state)
        order = [k for k, _ in rows]
        if code in _ENTER:
            chosen = dict(rows).get(ch.highlight) if ch.highlight is not None else None
            return [] if chosen is None else [cc.ClosePopups(), *chosen]
        if not order:
            return []
        step = _ARROWS[code]
        if ch.highlight in order:
            return [cc.HighlightEntry(order[(order.index(ch.highlight) + step) % len(order)])]
        return [cc.HighlightEntry(order[0] if step > 0 else order[-1])]

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        ch = state.chrome
        x, y = pointer.x, pointer.y
        item = cl.item_at(state, ch, x, y)
        if not ch.popup:
            if pointer.kind in _CLICKS and item is not None and item.kind is ItemKind.MENU_TITLE:
                return [cc.OpenMenu(item.index)]
            return None
        if pointer.kind is PointerKind.MOTION:  # a menu follows the pointer along the bar
            follow: list[Command] = [c.Motion(x, y)]
            if (item is not None and item.kind is ItemKind.MENU_TITLE
                    and item.index != ch.open_menu and ch.open_menu is not None):
                follow.append(cc.OpenMenu(item.index))
            return follow
        if pointer.kind not in _CLICKS:
            return []  # releases and the wheel stop here while a popup is open
        if item is None:
            return [cc.ClosePopups()]  # a click outside closes, and does nothing else
        if item.kind is ItemKind.CONTEXT_ENTRY:
            if item.index == 1 and not state.doc.arm.mirror:
                return []
            return [cc.ClosePopups(), *context_commands(item.index)]
        if item.kind is ItemKind.MENU_TITLE:
            return [cc.ClosePopups()] if item.index == ch.open_menu else [cc.OpenMenu(item.index)]
        if item.kind is ItemKind.MENU_ENTRY and ch.open_menu is not None:
            entry = MENUS[ch.open_menu].entries[item.index]
            if entry is None or not entry.enabled(state):
                return []  # a disabled entry: the menu stays open
            return [cc.ClosePopups(), *entry.commands(state, self.panels)]
        return [cc.ClosePopups()]

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        cd.draw_bar(surface, state, theme)
        cd.draw_open_menu(surface, state, theme)
        cd.draw_context(surface, state, theme)
        cd.draw_library_drag(surface, state, theme)
        if state.chrome.rested and state.drag is None and state.chrome.pointer is not None:
            self._tooltip(surface, state, theme, state.chrome.pointer)

    def _tooltip(self, surface: pygame.Surface, state: EditorState, theme: Theme,
                 pointer: tuple[float, float]) -> None:
        found = cd.tool_tip(state, cl.tool_rects(state))
        if found is not None:
            text, (x, y, _, h) = found
            cd.draw_tooltip(surface, state, theme, text, (x, y + h - 14))
        elif library_row_at(state, *pointer) is not None:
            cd.draw_tooltip(surface, state, theme, LIBRARY_TIP, (pointer[0] - 420, pointer[1]))
