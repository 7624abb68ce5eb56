"""Draw the hardware panel, the always-visible STOP button and the measured-pose ghost.

Reads a :class:`~robopose.ui.hardware.state.HardwareState`, never changes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pygame

from robopose.model import JointKind, JointTree, Pose
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.camera import Camera
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.hardware.calibration_view import calibration_lines
from robopose.ui.hardware.state import HardwareState, LinkStatus, in_rect, stop_button_rect

__all__ = ["draw_hardware_panel", "draw_measured", "draw_stop_button", "in_rect",
           "stop_button_rect"]
from robopose.ui.draw.style import Colour, Theme, mix

BODY = 20  # font size of the panel's text: 13 px high (pygame's default font)
HEADING = 24
PAD = 12  # [px]
GAP = 3  # [px] between lines
COLUMN_GAP = 10  # [px] between the servo table's columns
MEASURED = (255, 150, 60)  # the measured arm: orange, apart from every hue of the theme


@dataclass(frozen=True)
class Label:
    """One piece of text of the panel: where it goes [px], its font size and colour."""

    text: str
    rect: tuple[int, int, int, int]
    size: int
    colour: Colour


@dataclass
class PanelLayout:
    """The hardware panel as laid out: its labels, the torque dots and the fault box [px]."""

    labels: list[Label] = field(default_factory=list)
    dots: list[tuple[tuple[int, int], Colour]] = field(default_factory=list)
    fault_box: tuple[int, int, int, int] | None = None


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


def _wrap(text: str, width: int, size: int = BODY) -> list[str]:
    """``text`` broken into lines no wider than ``width`` [px] at font ``size``."""
    f = pr.font(size)
    lines: list[str] = []
    for word in text.split():
        if lines and f.size(f"{lines[-1]} {word}")[0] <= width:
            lines[-1] = f"{lines[-1]} {word}"
        else:
            lines.append(word)
    return lines or [""]


def _fit(text: str, width: int, size: int = BODY) -> str:
    """``text`` cut short with an ellipsis to fit ``width`` [px]."""
    f = pr.font(size)
    if f.size(text)[0] <= width:
        return text
    while text and f.size(text + "…")[0] > width:
        text = text[:-1]
    return text + "…"


class _Builder:
    """Lays out labels top to bottom inside the panel's text column; what would run past
    ``bottom`` [px] (a small window) is left out rather than drawn over the status bar."""

    def __init__(self, x: int, y: int, width: int, bottom: int) -> None:
        self.x, self.y, self.width, self.bottom = x, y, width, bottom
        self.out = PanelLayout()

    def label(self, text: str, x: int, colour: Colour, size: int = BODY,
              right: bool = False) -> Label:
        w, h = pr.font(size).size(text)
        label = Label(text, (x - w if right else x, self.y, w, h), size, colour)
        if self.y + h <= self.bottom:
            self.out.labels.append(label)
        return label

    def lines(self, texts, colour: Colour, indent: int = 0) -> None:
        for text in texts:
            for part in _wrap(text, self.width - indent):
                self.label(part, self.x + indent, colour)
                self.newline()

    def newline(self, size: int = BODY, extra: int = 0) -> None:
        self.y += pr.font(size).get_height() + GAP + extra


def hardware_panel_layout(hs: HardwareState, tree: JointTree, rect: tuple[int, int, int, int],
                          theme: Theme) -> PanelLayout:
    """Where every label of the hardware panel in ``rect`` (x, y, width, height) [px] goes."""
    x0, y0, w, h = rect
    b = _Builder(x0 + PAD, y0 + PAD, w - 2 * PAD, y0 + h - GAP)
    right = x0 + w - PAD
    b.label("HARDWARE", b.x, theme.label, HEADING)
    b.label("F11: pose panel", right, theme.text_dim, right=True)
    b.newline(HEADING, 4)
    status_colour = {LinkStatus.CONNECTED: theme.effector, LinkStatus.DISCONNECTED:
                     theme.text_dim, LinkStatus.FAULTED: theme.at_limit}[hs.status]
    status = b.label(hs.status.value, right, status_colour, right=True)
    b.label(_fit(f"port {hs.port}", status.rect[0] - b.x - COLUMN_GAP), b.x, theme.label)
    b.newline()
    b.lines(["F10 connect / disconnect, Shift+F10 next port, Ctrl+F10 list ports"],
            theme.text_dim)
    b.lines(hs.check, theme.label)
    for text, colour in calibration_lines(hs.calibration, theme):
        b.lines([text], colour)
    if hs.fault:
        top = b.y
        b.y += 4
        b.lines([hs.fault.replace("\n", " ")], (255, 255, 255), indent=6)
        b.out.fault_box = (b.x - 2, top, b.width + 4, b.y - top + 2)
        b.y += 8
    if hs.servos:
        _table(b, hs, tree, theme)
    mode = ("LIVE: soft start, the playback waits" if hs.live and hs.settling else
            "LIVE: the arm follows the screen" if hs.live else
            f"teach: {', '.join(hs.taught)} free to move by hand" if hs.taught else
            "playing on the bus: " + hs.progress if hs.playing else "idle")
    b.lines([mode], theme.target if hs.live or hs.playing else theme.label)
    if hs.live or hs.clamps:
        b.lines([f"clamped commands so far: {hs.clamps}"], theme.text_dim)
    tolerance = f"{hs.record_tolerance:g}° / {hs.record_tolerance:g} mm"
    b.lines([f"REC {hs.record_seconds:.1f} s, {hs.record_samples} samples (F9 ends it; within "
             f"{tolerance})" if hs.recording else
             f"F9 record the measured motion (Shift+F9 tolerance: {tolerance})"],
            theme.at_limit if hs.recording else theme.text_dim)
    b.y += 2
    b.lines(["Ctrl+L live, Ctrl+T torque all, Ctrl+Shift+T torque of the selected joint",
             "Ctrl+U teach the selected joint (Ctrl+Shift+U all)",
             "Ctrl+G measured pose as key, Ctrl+Shift+G into the library",
             "Ctrl+B play the animation on the bus",
             "Ctrl+K calibrate; Ctrl+Shift+K adopt, Ctrl+Alt+K clear the servos' calibration"],
            theme.text_dim)
    if hs.stats:
        b.y += 4
        b.lines(["last run on the bus"], theme.text_dim)
        b.lines(hs.stats, theme.label)
    return b.out


def draw_hardware_panel(surface: pygame.Surface, hs: HardwareState, tree: JointTree,
                        rect: tuple[int, int, int, int], theme: Theme) -> None:
    """The hardware panel in ``rect`` (x, y, width, height) [px] of ``surface``."""
    x0, y0, _, h = rect
    pygame.draw.rect(surface, theme.panel, rect)
    pygame.draw.line(surface, theme.panel_edge, (x0, y0), (x0, y0 + h))
    layout = hardware_panel_layout(hs, tree, rect, theme)
    if layout.fault_box is not None:
        pygame.draw.rect(surface, (255, 72, 72), layout.fault_box, 2, border_radius=4)
    for centre, colour in layout.dots:
        pr.disc(surface, colour, centre, 3.5, True)
    for label in layout.labels:
        pr.text(surface, label.text, label.rect[:2], label.size, label.colour)


def _table(b: _Builder, hs: HardwareState, tree: JointTree, theme: Theme) -> None:
    """The servo table: columns as wide as their widest entry, joint names cut to fit."""
    heads = ("id", "joint", "position", "°C", "load")
    rows = []
    for row in hs.servos:
        kind = tree.joint(row.joint).kind if row.joint in tree else JointKind.REVOLUTE
        temp = "-" if row.temperature is None else f"{row.temperature:.0f}"
        load = "-" if row.load is None else f"{row.load:+.0f}{row.load_unit}"
        rows.append((str(row.id), row.joint, _value(kind, row.position), temp, load))
    f = pr.font(BODY)
    widths = [max(f.size(t)[0] for t in column) for column in zip(heads, *rows)]
    dot = 10  # [px] the torque dot before the id
    spare = b.width - dot - sum(widths) - COLUMN_GAP * (len(widths) - 1)
    if spare < 0:  # long joint names: their column gives way
        widths[1] = max(widths[1] + spare, f.size("j…")[0])
    xs = [b.x + dot]
    for width in widths[:-1]:
        xs.append(xs[-1] + width + COLUMN_GAP)
    for x, head in zip(xs, heads):
        b.label(head, x, theme.text_dim)
    b.newline()
    for row, cells in zip(hs.servos, rows):
        colour = theme.at_limit if row.errors else theme.label
        height = f.get_height()
        if b.y + height <= b.bottom:
            b.out.dots.append(((b.x + 3, b.y + height // 2),
                               theme.effector if row.torque else theme.panel_edge))
        for k, (x, text) in enumerate(zip(xs, cells)):
            b.label(_fit(text, widths[k]) if k == 1 else text, x, colour)
        b.newline()
        if row.errors:
            b.lines(["error: " + ", ".join(row.errors)], theme.at_limit, indent=dot)
    b.lines(["green dot: torque on"], theme.text_dim)
