"""The hardware panel's parts of the window: the side panel's hardware page, and over the 3D
view the measured arm and the STOP button (always drawn, always first to get input)."""

from __future__ import annotations

import pygame

from robopose.ui.commands import Command
from robopose.ui.draw.style import Theme
from robopose.ui.editor.panel import viewport_surface
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.keys import HELP, hardware_keys, stop_keys
from robopose.ui.hardware.state import SidePage, stop_button_rect
from robopose.ui.hardware.view import draw_hardware_panel, draw_measured, draw_stop_button
from robopose.ui.panel import Help, Key, Pointer, PointerKind, Rect, in_rect
from robopose.ui.state import PANEL_WIDTH, STATUS_HEIGHT, EditorState


class StopOverlay:
    """The STOP button in the viewport's corner and the hardware panel's keys (Esc stops, and
    the panel's keys work from either side page), and the measured arm as a ghost."""

    help: Help = ()  # listed by the hardware page
    interactive = True

    def rect(self, state: EditorState) -> Rect | None:
        return stop_button_rect(state.layout.viewport)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return stop_keys(key, state) or hardware_keys(key, state)

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        if pointer.kind is PointerKind.PRESS and in_rect(self.rect(state), pointer.x, pointer.y):
            return [hs.Stop()]
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        viewport = viewport_surface(surface, state)
        h = state.hardware
        if h.connected and h.measured is not None and h.measured.names == state.tree.names:
            draw_measured(viewport, state.camera, state.tree, h.measured)
        vw, vh = viewport.get_size()
        draw_stop_button(viewport, stop_button_rect((0, 0, vw, vh)), h, theme)


class HardwarePage:
    """The side panel's hardware page (F11): port, connect check, servo table, live, stats."""

    help: Help = HELP
    interactive = False  # its keys are the overlay's, so they work from the pose page too

    def rect(self, state: EditorState) -> Rect | None:
        if state.side is not SidePage.HARDWARE:
            return None
        return (state.layout.width - PANEL_WIDTH, 0, PANEL_WIDTH,
                state.layout.height - STATUS_HEIGHT)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return None

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        width, height = surface.get_size()
        draw_hardware_panel(surface, state.hardware, state.tree,
                            (width - PANEL_WIDTH, 0, PANEL_WIDTH, height - STATUS_HEIGHT), theme)
