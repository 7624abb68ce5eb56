"""Draw the curves view: the chosen joints' values against time over their shaded limit bands,
a point on every key (the selected ones highlighted, with their tangent handles where a smooth
segment makes them act) and, with the derivatives on, velocity and
acceleration under it against the servo caps, the excess shaded red. Revolute values read in
degrees. Reads the state, never changes it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pygame

from robopose.model import JointKind
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.backdrop import nice_step
from robopose.ui.draw.style import Colour, Theme, mix
from robopose.ui.timeline.curves_data import (
    Curves,
    joint_caps,
    sample_curves,
    to_y,
    to_ys,
    value_range,
)
from robopose.ui.timeline.curves_geometry import handle_points, key_points
from robopose.ui.timeline.dope_base import window
from robopose.ui.timeline.dope_layout import CurvesLayout, SheetLayout, curves_layout
from robopose.ui.timeline.state import TimelineState

TEXT = 14  # [px]


def palette(theme: Theme) -> tuple[Colour, ...]:
    return (theme.revolute, theme.effector, theme.prismatic, theme.target, theme.residual,
            theme.axis_x)


def _unit(ts: TimelineState, joints: tuple[str, ...]) -> tuple[str, float]:
    revolute = all(ts.arm.tree.joint(n).kind is JointKind.REVOLUTE for n in joints)
    return ("deg", 180 / math.pi) if revolute else ("", 1.0)


def _frame(surface: pygame.Surface, cl: CurvesLayout, top: int, h: int, lo: float, hi: float,
           scale: float, label: str, theme: Theme) -> None:
    pygame.draw.rect(surface, mix(theme.panel, theme.background, 0.5), (cl.axis_x0, top,
                                                                       cl.axis_width, h))
    step = nice_step(max((hi - lo) * scale * 28.0 / max(h, 1), 1e-6))
    k = math.ceil(lo * scale / step)
    while k * step <= hi * scale + 1e-9:
        y = round(to_y(k * step / scale, lo, hi, top, h))
        pygame.draw.line(surface, theme.grid, (cl.axis_x0, y), (cl.axis_x0 + cl.axis_width, y))
        pr.text(surface, f"{k * step:g}", (cl.axis_x0 - 4, y), TEXT - 3, theme.text_dim,
                anchor="midright")
        k += 1
    pr.text(surface, label, (cl.x + 4, top + 1), TEXT - 3, theme.text_dim)


def _xs(cl: CurvesLayout, curves: Curves, start: float, span: float) -> np.ndarray:
    return cl.axis_x0 + (curves.times - start) / max(span, 1e-9) * cl.axis_width


def _values(surface: pygame.Surface, ts: TimelineState, cl: CurvesLayout, curves: Curves,
            lay: SheetLayout, start: float, span: float, theme: Theme) -> None:
    top, h = cl.graphs()[0]
    lo, hi = value_range(ts.arm, curves.joints, ts.timeline)
    unit, scale = _unit(ts, curves.joints)
    _frame(surface, cl, top, h, lo, hi, scale, unit, theme)
    colours = palette(theme)
    for k, name in enumerate(curves.joints):  # limit bands, faint, under every curve
        jlo, jhi = ts.arm.tree.limits(name)
        if math.isfinite(jlo) and math.isfinite(jhi):
            y0, y1 = to_y(jhi, lo, hi, top, h), to_y(jlo, lo, hi, top, h)
            band = mix(theme.panel, colours[k % len(colours)], 0.10)
            pygame.draw.rect(surface, band, (cl.axis_x0, round(y0), cl.axis_width,
                                             max(1, round(y1 - y0))))
            for y in (y0, y1):
                pygame.draw.line(surface, mix(theme.panel, colours[k % len(colours)], 0.35),
                                 (cl.axis_x0, round(y)), (cl.axis_x0 + cl.axis_width, round(y)))
    xs = _xs(cl, curves, start, span)
    for k, name in enumerate(curves.joints):
        ys = to_ys(curves.values[:, k], lo, hi, top, h)
        pygame.draw.lines(surface, colours[k % len(colours)], False,
                          np.column_stack((xs, ys)).tolist(), 2)
        pr.text(surface, name, (cl.axis_x0 + 6 + 90 * k, top + 2), TEXT - 2,
                colours[k % len(colours)])
    selection = ts.sheet.selection
    order = {n: k for k, n in enumerate(curves.joints)}
    marks = [point(c, theme.link_edge, 4) for c in colours]
    picked = point(theme.selected, theme.link_edge, 5)
    blits = []
    for cell, x, y, _, _, _ in key_points(ts, lay, curves.joints, start, span):
        if cell in selection:
            blits.append((picked, (int(x) - 6, int(y) - 6)))
        else:
            blits.append((marks[order[cell[1]] % len(marks)], (int(x) - 5, int(y) - 5)))
    surface.blits(blits, doreturn=False)
    for _, _, kx, ky, hx, hy in handle_points(ts, lay, curves.joints, start, span):
        pygame.draw.aaline(surface, theme.label, (kx, ky), (hx, hy))
        pygame.draw.circle(surface, theme.label, (round(hx), round(hy)), 4)
        pygame.draw.circle(surface, theme.link_edge, (round(hx), round(hy)), 4, 1)


@lru_cache(maxsize=16)
def point(colour: Colour, edge: Colour, r: int) -> pygame.Surface:
    """A key point: a square of half-width ``r`` [px] with a dark rim, drawn once."""
    out = pygame.Surface((2 * r + 3, 2 * r + 3))
    out.fill(edge)
    pygame.draw.rect(out, colour, (1, 1, 2 * r + 1, 2 * r + 1))
    return out


def _derivative(surface: pygame.Surface, ts: TimelineState, cl: CurvesLayout, curves: Curves,
                which: int, start: float, span: float, theme: Theme) -> None:
    top, h = cl.graphs()[which]
    data = curves.velocity if which == 1 else curves.acceleration
    assert data is not None
    caps = [joint_caps(ts.arm, n)[which - 1] for n in curves.joints]
    peak = max([float(np.max(np.abs(data))) if data.size else 0.0]
               + [c for c in caps if c is not None] + [1e-6])
    lo, hi = -1.1 * peak, 1.1 * peak
    unit, scale = _unit(ts, curves.joints)
    label = f"{'velocity' if which == 1 else 'acceleration'} {unit}/s{'' if which == 1 else '²'}"
    _frame(surface, cl, top, h, lo, hi, scale, label, theme)
    xs = _xs(cl, curves, start, span)
    colours = palette(theme)
    excess = mix(theme.panel, theme.at_limit, 0.7)
    for k, cap in enumerate(caps):
        ys = to_ys(data[:, k], lo, hi, top, h)
        if cap is not None:
            for sign in (1, -1):
                y = round(to_y(sign * cap, lo, hi, top, h))
                pygame.draw.line(surface, theme.at_limit, (cl.axis_x0, y),
                                 (cl.axis_x0 + cl.axis_width, y))
            over = np.nonzero(np.abs(data[:, k]) > cap)[0]
            for j in over:  # the excess, shaded between the cap and the curve
                y_cap = to_y(math.copysign(cap, float(data[j, k])), lo, hi, top, h)
                pygame.draw.line(surface, excess, (round(xs[j]), round(y_cap)),
                                 (round(xs[j]), round(ys[j])), 2)
        pygame.draw.lines(surface, colours[k % len(colours)], False,
                          np.column_stack((xs, ys)).tolist(), 1)


def draw_curves(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout,
                joints: tuple[str, ...], theme: Theme) -> None:
    """Draw the curves view of ``joints`` into the right part of ``lay``."""
    cl = curves_layout(lay, ts.sheet.derivatives)
    if cl is None:
        return
    rect = pygame.Rect(cl.x, cl.y, cl.width, cl.height)
    pygame.draw.rect(surface, theme.panel, rect)
    pygame.draw.line(surface, theme.panel_edge, rect.topleft, rect.bottomleft)
    pygame.draw.line(surface, theme.panel_edge, rect.topleft, rect.topright)
    title = "curves" + ("  velocity, acceleration vs caps" if ts.sheet.derivatives else "")
    pr.text(surface, title, (cl.x + 6, cl.y + 3), TEXT - 1, theme.text_dim)
    if not joints:
        pr.text(surface, "select keys (or a joint) to see their curves", (cl.x + 6, cl.y + 40),
                TEXT, theme.text_dim)
        return
    start, span = window(ts)
    curves = sample_curves(ts.animation, joints, start, span, ts.sheet.derivatives)
    clip = surface.get_clip()
    surface.set_clip(rect)
    _values(surface, ts, cl, curves, lay, start, span, theme)
    if ts.sheet.derivatives:
        _derivative(surface, ts, cl, curves, 1, start, span, theme)
        _derivative(surface, ts, cl, curves, 2, start, span, theme)
    x = round(cl.time_to_x(ts.playhead, start, span))
    if cl.axis_x0 <= x <= cl.axis_x0 + cl.axis_width:
        pygame.draw.line(surface, theme.target, (x, cl.y + cl.TOP), (x, cl.y + cl.height))
    surface.set_clip(clip)
