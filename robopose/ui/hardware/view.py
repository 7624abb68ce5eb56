"""Draw the hardware panel, the always-visible STOP button and the measured-pose ghost.

Reads a :class:`~robopose.ui.hardware.state.HardwareState`, never changes it.
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pygame

from robopose.model import JointKind, JointTree, Pose
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.camera import Camera
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.hardware.state import HardwareState, LinkStatus, in_rect, stop_button_rect

__all__ = ["draw_hardware_panel", "draw_measured", "draw_stop_button", "in_rect",
           "stop_button_rect"]
from robopose.ui.draw.style import Theme, mix

ROW = 18  # [px]
TEXT = 17  # [px]
PAD = 12  # [px]
MEASURED = (255, 150, 60)  # the measured arm: orange, apart from every hue of the theme


def draw_stop_button(surface: pygame.Surface, rect: tuple[int, int, int, int],
                     hs: HardwareState, theme: Theme) -> None:
    """The STOP button: bright while something can move, dim otherwise; always drawn."""
    active = hs.live or hs.playing
    base = (200, 40, 40) if active else mix((200, 40, 40), theme.panel, 0.55)
    r = pygame.Rect(rect)
    pygame.draw.rect(surface, base, r, border_radius=7)
    pygame.draw.rect(surface, (255, 220, 220) if active else theme.panel_edge, r, 2,
                     border_radius=7)
    pr.text(surface, "STOP  Esc", r.center, 22, (255, 255, 255), anchor="center")


def draw_measured(surface: pygame.Surface, camera: Camera, tree: JointTree, pose: Pose,
                  unit: float = 1.0) -> None:
    """The measured pose as a thin orange outline arm, so lag and clamps show beside the
    commanded arm."""
    geo = arm_geometry(tree, pose)
    if not geo.links:
        return
    ends = camera.project(np.array([p for link in geo.links for p in (link.start, link.end)]))
    for k in range(len(geo.links)):
        pr.line(surface, MEASURED, tuple(ends[2 * k]), tuple(ends[2 * k + 1]), 2.0 * unit, True)
    for p in camera.project(geo.positions):
        pr.ring(surface, MEASURED, tuple(p), 5.0 * unit, 1.5 * unit, True)


def _value(kind: JointKind, v: float | None) -> str:
    if v is None or not math.isfinite(v):
        return "-"
    return f"{math.degrees(v):+6.1f}°" if kind is JointKind.REVOLUTE else f"{v * 1000:+5.1f}mm"


def _lines(surface, lines, x, y, colour, width_chars: int = 40, size: int = TEXT) -> int:
    for line in lines:
        for part in textwrap.wrap(line, width_chars) or [""]:
            pr.text(surface, part, (x, y), size, colour)
            y += ROW - (TEXT - size)
    return y


def draw_hardware_panel(surface: pygame.Surface, hs: HardwareState, tree: JointTree,
                        rect: tuple[int, int, int, int], theme: Theme) -> None:
    """The hardware panel in ``rect`` (x, y, width, height) [px] of ``surface``."""
    x0, y0, w, h = rect
    pygame.draw.rect(surface, theme.panel, rect)
    pygame.draw.line(surface, theme.panel_edge, (x0, y0), (x0, y0 + h))
    x, y = x0 + PAD, y0 + PAD
    pr.text(surface, "HARDWARE", (x, y), 24, theme.label)
    pr.text(surface, "F11: pose panel", (x0 + w - PAD, y + 4), TEXT - 3, theme.text_dim,
            anchor="topright")
    y += 30
    status_colour = {LinkStatus.CONNECTED: theme.effector, LinkStatus.DISCONNECTED:
                     theme.text_dim, LinkStatus.FAULTED: theme.at_limit}[hs.status]
    pr.text(surface, f"port {hs.port}", (x, y), TEXT, theme.label)
    pr.text(surface, hs.status.value, (x0 + w - PAD, y), TEXT, status_colour, anchor="topright")
    y += ROW
    y = _lines(surface, ["F10 connect / disconnect, Shift+F10 next port, Ctrl+F10 list ports"],
               x, y, theme.text_dim, 44, TEXT - 3) + 4
    y = _lines(surface, hs.check, x, y, theme.label, 40, TEXT - 2) + 4
    if hs.fault:
        box_top = y
        y = _lines(surface, [hs.fault.replace("\n", " ")], x + 4, y + 4, (255, 255, 255), 38,
                   TEXT - 2) + 4
        pygame.draw.rect(surface, (255, 72, 72), (x - 2, box_top, w - 2 * PAD + 4, y - box_top),
                         2, border_radius=4)
        y += 6
    if hs.servos:
        y = _table(surface, hs, tree, x, y, w, theme)
    mode = ("LIVE: soft start, the playback waits" if hs.live and hs.settling else
            "LIVE: the arm follows the screen" if hs.live else
            f"teach: {', '.join(hs.taught)} free to move by hand" if hs.taught else
            "playing on the bus: " + hs.progress if hs.playing else "idle")
    pr.text(surface, mode, (x, y), TEXT, theme.target if hs.live or hs.playing else theme.label)
    y += ROW
    if hs.live or hs.clamps:
        pr.text(surface, f"clamped commands so far: {hs.clamps}", (x, y), TEXT - 2,
                theme.text_dim)
        y += ROW
    keys = ["Ctrl+L live   Ctrl+T torque all   Ctrl+Shift+T torque of the selected joint",
            "Ctrl+U teach the selected joint (Ctrl+Shift+U all)",
            "Ctrl+G measured pose as key, Ctrl+Shift+G into the library",
            "Ctrl+B play the animation on the bus"]
    y = _lines(surface, keys, x, y + 2, theme.text_dim, 46, TEXT - 4) + 4
    if hs.stats:
        pr.text(surface, "last run on the bus", (x, y), TEXT - 2, theme.text_dim)
        y += ROW
        _lines(surface, hs.stats, x, y, theme.label, 48, TEXT - 5)


def _table(surface, hs: HardwareState, tree: JointTree, x: int, y: int, w: int,
           theme: Theme) -> int:
    cols = (10, 40, 108, 178, 212)
    for c, head in zip(cols, ("id", "joint", "position", "°C", "load")):
        pr.text(surface, head, (x + c, y), TEXT - 3, theme.text_dim)
    y += ROW - 2
    for row in hs.servos:
        kind = tree.joint(row.joint).kind if row.joint in tree else JointKind.REVOLUTE
        bad = bool(row.errors)
        colour = theme.at_limit if bad else theme.label
        dot = theme.effector if row.torque else theme.panel_edge
        pr.disc(surface, dot, (x + 2, y + 7), 3.5, True)
        temp = "-" if row.temperature is None else f"{row.temperature:.0f}"
        load = "-" if row.load is None else f"{row.load:+.0f}{row.load_unit}"
        for c, text in zip(cols, (str(row.id), row.joint, _value(kind, row.position), temp,
                                  load)):
            pr.text(surface, text, (x + c, y), TEXT - 2, colour)
        y += ROW - 2
        if bad:
            pr.text(surface, "  error: " + ", ".join(row.errors), (x + 30, y), TEXT - 3,
                    theme.at_limit)
            y += ROW - 2
    pr.text(surface, "green dot: torque on", (x, y), TEXT - 4, theme.text_dim)
    return y + ROW
