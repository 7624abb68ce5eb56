"""The hardware panel, the STOP button and the measured ghost draw headless from any state."""

import pygame
import pytest

from robopose.ui.draw.camera import Camera
from robopose.ui.draw.geometry import default_camera
from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.hardware.state import HardwareState, LinkStatus, ServoRow
from robopose.ui.hardware.view import (
    MEASURED,
    draw_hardware_panel,
    draw_measured,
    draw_stop_button,
    in_rect,
    stop_button_rect,
)

from .timeline_support import omx_arm

ROWS = tuple(ServoRow(11 + k, j, "XM430-W350", 0.1 * k, 30.0, 12.0, "mA", (), k % 2 == 0)
             for k, j in enumerate(("joint1", "joint2", "joint3", "joint4", "gripper")))


@pytest.mark.parametrize("state", [
    HardwareState(),
    HardwareState(status=LinkStatus.CONNECTED, check=("Connected to sim://.",), servos=ROWS,
                  live=True, clamps=3),
    HardwareState(status=LinkStatus.FAULTED, servos=(
        *ROWS[:2], ServoRow(13, "joint3", "XM430-W350", errors=("Overload",))),
        fault="servo 13: error 0x20: joint 'joint3': hardware error: Overload; arm stopped",
        stats=("phases    soft start 0.50 s", "rate      100.0 Hz")),
])
def test_panel_draws_every_state(state):
    surface = pygame.Surface((1280, 800))
    draw_hardware_panel(surface, state, omx_arm().tree, (980, 0, 300, 772), DEFAULT_THEME)
    assert surface.get_at((990, 700))[:3] == DEFAULT_THEME.panel
    assert surface.get_at((10, 10))[:3] == (0, 0, 0)


def test_stop_button_is_where_clicks_find_it_and_brighter_when_live():
    rect = stop_button_rect((0, 0, 980, 772))
    x, y, w, h = rect
    assert in_rect(rect, x + w / 2, y + h / 2) and not in_rect(rect, x + w + 1, y)
    idle, live = pygame.Surface((200, 80)), pygame.Surface((200, 80))
    draw_stop_button(idle, rect, HardwareState(), DEFAULT_THEME)
    draw_stop_button(live, rect, HardwareState(live=True), DEFAULT_THEME)
    assert live.get_at((x + 6, y + h // 2))[0] > idle.get_at((x + 6, y + h // 2))[0]


def test_measured_ghost_is_drawn_in_its_own_colour():
    arm = omx_arm()
    surface = pygame.Surface((400, 300))
    camera: Camera = default_camera(arm.tree, 400, 300).fit(
        [[0.3, 0.3, 0.4], [-0.3, -0.3, 0.0]])
    draw_measured(surface, camera, arm.tree, arm.named_pose("home"))
    pixels = pygame.surfarray.array3d(surface).reshape(-1, 3)
    assert any(tuple(p) == MEASURED for p in pixels)
