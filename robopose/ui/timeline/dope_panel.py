"""The dope sheet and the curves view as one panel between the 3D view and the timeline strip:
its keys, the pointer on it (a press selects, boxes, scrubs or grabs keys; the drag follows the
pointer anywhere until released; the wheel zooms or pans the time axis), its drawing.

Mouse events carry no modifiers, so Alt and Ctrl are read from pygame's keyboard state when
the pointer acts (Shift also comes with the press)."""

from __future__ import annotations

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.draw.style import Theme
from robopose.ui.panel import Help, Key, Pointer, PointerKind, Rect, in_rect
from robopose.ui.state import EditorState, EntryPurpose
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline.curves_geometry import curve_joints
from robopose.ui.timeline.curves_view import draw_curves
from robopose.ui.timeline.dope_base import marker_at
from robopose.ui.timeline.dope_keys import HELP, dope_keys
from robopose.ui.timeline.dope_layout import SheetLayout
from robopose.ui.timeline.dope_view import draw_dope_sheet


def sheet_layout(state: EditorState) -> SheetLayout:
    return SheetLayout(*state.layout.sheet, curves=state.timeline.sheet.curves)


def _mods() -> tuple[bool, bool, bool]:
    """(Shift, Ctrl, Alt) held now (none before the window opens)."""
    mods = pygame.key.get_mods() if pygame.display.get_init() else 0
    return (bool(mods & pygame.KMOD_SHIFT), bool(mods & (pygame.KMOD_CTRL | pygame.KMOD_META)),
            bool(mods & pygame.KMOD_ALT))


class DopeSheet:
    help: Help = HELP
    interactive = True

    def rect(self, state: EditorState) -> Rect | None:
        return state.layout.sheet if state.layout.sheet_height > 0 else None

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return dope_keys(key, state)

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        x, y = pointer.x, pointer.y
        lay = sheet_layout(state)
        shift, ctrl, alt = _mods()
        if state.timeline.sheet.drag is not None:
            if pointer.kind is PointerKind.MOTION:
                return [dk.SheetMotion(x, y, lay, alt)]
            if pointer.kind is PointerKind.RELEASE:
                return [dk.SheetRelease()]
        if not in_rect(self.rect(state), x, y):
            return None
        if pointer.kind is PointerKind.WHEEL:
            return [dk.SheetWheel(x, pointer.steps, lay, pan=ctrl)]
        if pointer.kind is PointerKind.DOUBLE and lay.in_dope(x, y) and y < lay.rows_y \
                and y >= lay.marker_y and marker_at(state.timeline, lay, x) is not None:
            return [dk.SheetPress(x, y, lay), dk.SheetRelease(),
                    c.BeginEntry(EntryPurpose.MARKER_NAME)]
        if pointer.kind in (PointerKind.PRESS, PointerKind.DOUBLE):
            if pointer.button is c.Button.RIGHT:
                return []
            joints = curve_joints(state.timeline, state.selected)
            return [dk.SheetPress(x, y, lay, shift=pointer.shift or shift, alt=alt,
                                  middle=pointer.button is c.Button.MIDDLE, joints=joints)]
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        lay = sheet_layout(state)
        ts = state.timeline
        draw_dope_sheet(surface, ts, lay, theme)
        if lay.curves:
            draw_curves(surface, ts, lay, curve_joints(ts, state.selected), theme)
