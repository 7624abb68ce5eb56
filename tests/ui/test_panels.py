"""The window's panels: each draws where its rect says, and takes the input that lands on it."""

from dataclasses import replace

import pygame

from robopose.ui import commands as c
from robopose.ui.dialogs import Dialogs
from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.editor.panel import PosePage, StatusBar, Viewport
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.panel import HardwarePage, StopOverlay
from robopose.ui.hardware.state import LinkStatus, SidePage, stop_button_rect
from robopose.ui.hardware.view import MEASURED
from robopose.ui.panel import Key, Pointer, PointerKind, in_rect
from robopose.ui.panels import PANELS
from robopose.ui.state import Question, initial_state
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline.panel import TimelineStrip
from robopose.ui.view import draw_editor

from .timeline_support import omx_arm


def test_strip_and_hardware_page_are_drawn_where_the_layout_puts_them():
    state = replace(initial_state(omx_arm()), side=SidePage.HARDWARE)
    surface = pygame.Surface((1280, 800))
    draw_editor(surface, state, DEFAULT_THEME, (HardwarePage(), TimelineStrip()))
    x, y, _, h = state.layout.strip
    assert surface.get_at((x + 3, y + h - 3))[:3] == DEFAULT_THEME.panel
    assert surface.get_at((1275, 700))[:3] == DEFAULT_THEME.panel
    assert surface.get_at((500, 300))[:3] == (0, 0, 0)  # the viewport is left alone


def test_a_panel_that_is_not_shown_is_not_drawn():
    state = initial_state(omx_arm())
    assert HardwarePage().rect(state) is None and PosePage().rect(state) is not None
    surface = pygame.Surface((1280, 800))
    draw_editor(surface, state, DEFAULT_THEME, (HardwarePage(),))
    assert surface.get_at((1275, 700))[:3] == (0, 0, 0)


def test_measured_ghost_only_while_connected():
    state = initial_state(omx_arm())
    idle, live = pygame.Surface((1280, 800)), pygame.Surface((1280, 800))
    StopOverlay().draw(idle, replace(state, hardware=replace(
        state.hardware, measured=state.doc.pose)), DEFAULT_THEME)
    StopOverlay().draw(live, replace(state, hardware=replace(
        state.hardware, measured=state.doc.pose, status=LinkStatus.CONNECTED)), DEFAULT_THEME)

    def orange(s):
        return sum(1 for p in pygame.surfarray.array3d(s).reshape(-1, 3) if tuple(p) == MEASURED)

    assert orange(idle) == 0 < orange(live)


def test_every_panel_has_a_rect_inside_the_window_or_none():
    state = initial_state(omx_arm())
    for panel in PANELS:
        rect = panel.rect(state)
        if rect is not None:
            x, y, w, h = rect
            assert x >= 0 and y >= 0 and x + w <= 1280 and y + h <= 800, panel


def test_pointer_goes_to_the_panel_it_lands_on():
    state = initial_state(omx_arm())
    sx, sy, _, _ = stop_button_rect(state.layout.viewport)
    press = Pointer(PointerKind.PRESS, sx + 4, sy + 4)
    assert StopOverlay().pointer(press, state) == [hs.Stop()]
    x, y, _, h = state.layout.strip
    on_strip = Pointer(PointerKind.PRESS, x + 300, y + h // 2)
    (strip_press,) = TimelineStrip().pointer(on_strip, state)
    assert isinstance(strip_press, tc.StripPress)
    assert StopOverlay().pointer(on_strip, state) is None
    assert Viewport().pointer(Pointer(PointerKind.WHEEL, 300, 300, steps=2.0), state) == [
        c.Wheel(300, 300, 2.0)]
    assert PosePage().pointer(press, state) is None and StatusBar().pointer(press, state) is None


def test_an_open_dialog_takes_keys_and_clicks_but_not_the_stop():
    state = replace(initial_state(omx_arm()), question=Question.REMOVE_JOINT)
    dialogs = Dialogs()
    assert dialogs.key(Key(pygame.K_y), state) == [c.Answer(True)]
    assert dialogs.key(Key(pygame.K_a), state) == []
    assert dialogs.pointer(Pointer(PointerKind.PRESS, 10, 10), state) == []
    assert dialogs.pointer(Pointer(PointerKind.MOTION, 10, 10), state) is None
    assert StopOverlay().key(Key(pygame.K_ESCAPE), state) == [hs.Stop(), c.Answer(False)]
    assert dialogs.key(Key(pygame.K_y), replace(state, question=None)) is None
    assert in_rect(dialogs.rect(state), 5, 5) and dialogs.rect(replace(state, question=None)) is None
