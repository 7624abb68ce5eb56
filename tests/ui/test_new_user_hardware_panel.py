"""The hardware panel as a new user reads it at 1280x800: text at least 13 px high, body text
at a contrast of at least 4.5:1 against the panel, no label over another; laid out from the
state the real editor loop reaches after F11 and F10 on the branching figure."""

import argparse
import itertools

import pygame
import pytest

from robopose.cli.edit_panels import with_panels
from robopose.config import load_arm
from robopose.ui.app import run
from robopose.ui.draw.style import DEFAULT_THEME, Colour
from robopose.ui.hardware.state import HardwareState, LinkStatus, ServoRow
from robopose.ui.hardware.view import hardware_panel_layout
from robopose.ui.state import PANEL_WIDTH, STATUS_HEIGHT, Layout, initial_state
from tests.helpers import CONFIGS

from .loop_support import FakeClock

MIN_HEIGHT = 13  # [px]
MIN_CONTRAST = 4.5


def luminance(c: Colour) -> float:
    """Relative luminance of an sRGB colour (WCAG 2)."""
    def channel(v: int) -> float:
        s = v / 255
        return s / 12.92 if s <= 0.03928 else ((s + 0.055) / 1.055) ** 2.4

    r, g, b = (channel(v) for v in c)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: Colour, b: Colour) -> float:
    hi, lo = sorted((luminance(a), luminance(b)), reverse=True)
    return (hi + 0.05) / (lo + 0.05)


def overlaps(a, b) -> bool:
    return pygame.Rect(a).colliderect(pygame.Rect(b))


def check_readable(hardware: HardwareState, tree, width=1280, height=800):
    rect = (width - PANEL_WIDTH, 0, PANEL_WIDTH, height - STATUS_HEIGHT)
    layout = hardware_panel_layout(hardware, tree, rect, DEFAULT_THEME)
    assert layout.labels
    panel = pygame.Rect(rect)
    for label in layout.labels:
        assert label.rect[3] >= MIN_HEIGHT, label
        assert contrast(label.colour, DEFAULT_THEME.panel) >= MIN_CONTRAST, label
        assert panel.contains(pygame.Rect(label.rect)), label
    for a, b in itertools.combinations(layout.labels, 2):
        assert not overlaps(a.rect, b.rect), (a, b)
    return layout


def editor_args(**over):
    values = dict(animation=None, port=None, connect=False, live=False, play=False)
    values.update(over)
    return argparse.Namespace(**values)


def test_the_panel_after_f11_and_f10_on_the_branching_figure_is_readable():
    arm = load_arm(CONFIGS / "planar_branching.yaml")
    state, runtime = with_panels(initial_state(arm, layout=Layout(1280, 800)), arm,
                                 editor_args())

    def script(frame, s):
        if frame == 0:
            pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_F11, mod=0,
                                                 unicode=""))
        if frame == 1:
            pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_F10, mod=0,
                                                 unicode=""))

    result = run(state, max_frames=4, clock=FakeClock(), fps=None, before_frame=script,
                 runner=runtime)
    hardware = result.state.hardware
    assert hardware.status is LinkStatus.CONNECTED and len(hardware.servos) == 9
    layout = check_readable(hardware, arm.tree)
    texts = [label.text for label in layout.labels]
    assert "spine" in texts and "l_shoulder" in texts and "r_shoulder" in texts


LONG = ("waist", "a_joint_with_a_very_long_name", "l_shoulder", "spine")


@pytest.mark.parametrize("hardware", [
    HardwareState(),
    HardwareState(status=LinkStatus.FAULTED, port="/dev/serial/by-id/usb-FTDI_FT232R_USB_UART",
                  servos=tuple(ServoRow(200 + k, j, "XL430-W250", -3.0, 71.0, -1750.0, "mA",
                                        ("Overload", "Overheating") if k == 1 else (), k % 2 == 0)
                               for k, j in enumerate(LONG)),
                  fault="servo 201: error 0x20: joint 'a_joint_with_a_very_long_name': hardware "
                  "error: Overload; arm stopped", check=("Connected to /dev/ttyUSB0.",),
                  clamps=12, stats=("phases    soft start 0.50 s", "rate      100.0 Hz")),
    HardwareState(status=LinkStatus.CONNECTED, live=True, settling=True, taught=LONG),
], ids=["idle", "faulted with long names", "live"])
def test_every_state_of_the_panel_is_readable(hardware):
    from tests.ui.conftest import figure_arm

    tree = figure_arm().tree
    check_readable(hardware, tree)
    check_readable(hardware, tree, 640, 400)  # the smallest window keeps the panel's width
