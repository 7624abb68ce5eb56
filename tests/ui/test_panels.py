"""The panels' part of the window: strip, hardware page, STOP button, measured ghost."""

from dataclasses import replace

import pygame

from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.hardware.state import LinkStatus, SidePage
from robopose.ui.hardware.view import MEASURED
from robopose.ui.panels import draw_panels, draw_viewport_extras
from robopose.ui.state import initial_state

from .timeline_support import omx_arm


def test_strip_and_hardware_page_are_drawn_where_the_layout_puts_them():
    state = initial_state(omx_arm())
    surface = pygame.Surface((1280, 800))
    draw_panels(surface, replace(state, side=SidePage.HARDWARE), DEFAULT_THEME)
    x, y, _, h = state.layout.strip
    assert surface.get_at((x + 3, y + h - 3))[:3] == DEFAULT_THEME.panel
    assert surface.get_at((1275, 700))[:3] == DEFAULT_THEME.panel
    assert surface.get_at((500, 300))[:3] == (0, 0, 0)  # the viewport is left alone


def test_measured_ghost_only_while_connected():
    state = initial_state(omx_arm())
    idle, live = pygame.Surface((980, 622)), pygame.Surface((980, 622))
    draw_viewport_extras(idle, replace(state, hardware=replace(
        state.hardware, measured=state.doc.pose)), DEFAULT_THEME)
    draw_viewport_extras(live, replace(state, hardware=replace(
        state.hardware, measured=state.doc.pose, status=LinkStatus.CONNECTED)), DEFAULT_THEME)

    def orange(s):
        return sum(1 for p in pygame.surfarray.array3d(s).reshape(-1, 3) if tuple(p) == MEASURED)

    assert orange(idle) == 0 < orange(live)
