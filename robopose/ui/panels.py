"""The timeline and hardware panels' part of the editor window: the strip, the hardware page
of the side panel, the STOP button and the measured-pose ghost. Reads the state only."""

from __future__ import annotations

import pygame

from robopose.ui.draw.style import Theme
from robopose.ui.hardware.state import SidePage, stop_button_rect
from robopose.ui.hardware.view import draw_hardware_panel, draw_measured, draw_stop_button
from robopose.ui.state import PANEL_WIDTH, STATUS_HEIGHT, EditorState
from robopose.ui.timeline.layout import StripLayout
from robopose.ui.timeline.view import draw_timeline


def draw_viewport_extras(viewport: pygame.Surface, state: EditorState, theme: Theme) -> None:
    """Over the 3D view: the measured arm (when a bus is connected) and the STOP button."""
    hw = state.hardware
    if hw.connected and hw.measured is not None:
        draw_measured(viewport, state.camera, state.tree, hw.measured)
    vw, vh = viewport.get_size()
    draw_stop_button(viewport, stop_button_rect((0, 0, vw, vh)), hw, theme)


def draw_panels(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    """The timeline strip, and the hardware page when the side panel shows it."""
    width, height = surface.get_size()
    if state.timeline is not None and state.layout.timeline_height > 0:
        x, y, w, h = state.layout.strip
        draw_timeline(surface, state.timeline, StripLayout(x, y, min(w, width - x), h), theme)
    if state.side is SidePage.HARDWARE:
        draw_hardware_panel(surface, state.hardware, state.tree,
                            (width - PANEL_WIDTH, 0, PANEL_WIDTH, height - STATUS_HEIGHT), theme)
