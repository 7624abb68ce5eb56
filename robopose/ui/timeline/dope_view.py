"""Draw the dope sheet: joint names (indented by depth, a triangle on a foldable branch), the
ruler with the play and loop ranges, the marker lane, a summary row and a row per joint with a
diamond per key that sets it, the selection, a box being dragged, the playhead.

Keys are blits of one pre-drawn diamond (a few thousand a frame cost about a millisecond);
only keys within the shown time are drawn. Reads the state, never changes it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pygame

from robopose.ui.draw import primitives as pr
from robopose.ui.draw.backdrop import nice_step
from robopose.ui.draw.style import Colour, Theme, mix
from robopose.ui.timeline.dope_base import rows, window
from robopose.ui.timeline.dope_cells import key_table
from robopose.ui.timeline.dope_layout import MARKER_H, NAMES_W, ROW_H, RULER_H, SheetLayout
from robopose.ui.timeline.dope_state import SheetDragKind
from robopose.ui.timeline.layer_cache import Layer
from robopose.ui.timeline.state import TimelineState

TEXT = 15  # [px] font size


@lru_cache(maxsize=16)
def diamond(colour: Colour, radius: int, edge: Colour) -> pygame.Surface:
    """A key mark: a filled diamond of ``radius`` [px] with a dark rim."""
    size = 2 * radius + 1
    out = pygame.Surface((size, size), pygame.SRCALPHA)
    c = radius
    pygame.draw.polygon(out, edge, [(c, 0), (size - 1, c), (c, size - 1), (0, c)])
    pygame.draw.polygon(out, colour, [(c, 1), (size - 2, c), (c, size - 2), (1, c)])
    return out


def _ruler(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout, theme: Theme,
           start: float, span: float) -> None:
    x0, w, y = lay.axis_x0, lay.axis_width, lay.y
    duration = ts.duration
    for (lo, hi), colour, dy in ((ts.transport.play_range(duration), theme.effector, 0),
                                 (ts.transport.loop_range(duration), theme.prismatic, 4)):
        if duration > 0 and (lo > 0 or hi < duration):
            a = max(lay.time_to_x(lo, start, span), x0)
            b = min(lay.time_to_x(hi, start, span), x0 + w)
            if b > a:
                pygame.draw.rect(surface, mix(theme.panel, colour, 0.35),
                                 (round(a), y + 13 + dy, round(b - a), 3))
    step = nice_step(max(span * 70.0 / w, 1e-3))
    k = int(start // step)
    while k * step <= start + span + 1e-9:
        t = k * step
        x = round(lay.time_to_x(t, start, span))
        if x >= x0:
            pygame.draw.line(surface, theme.grid_major, (x, y + RULER_H - 6), (x, y + RULER_H))
            pr.text(surface, f"{t:g}", (x + 3, y + 2), TEXT - 3, theme.text_dim)
            pygame.draw.line(surface, theme.grid, (x, lay.rows_y), (x, lay.y + lay.height))
        k += 1


def _markers(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout, theme: Theme,
             start: float, span: float) -> None:
    y = lay.marker_y
    pygame.draw.line(surface, theme.panel_edge, (lay.axis_x0, y), (lay.axis_x0 + lay.axis_width, y))
    for m in ts.markers:
        x = lay.time_to_x(m.time, start, span)
        if lay.axis_x0 - 1 <= x <= lay.axis_x0 + lay.axis_width + 1:
            pr.polygon(surface, theme.residual, [(x - 4, y + 2), (x + 4, y + 2), (x, y + 9)], True)
            pr.text(surface, m.name, (x + 6, y + 1), TEXT - 3, theme.residual)
            pygame.draw.line(surface, mix(theme.panel, theme.residual, 0.4), (round(x), lay.rows_y),
                             (round(x), lay.y + lay.height))


def _names(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout, theme: Theme) -> None:
    for k, row in enumerate(rows(ts)):
        y = lay.row_y(k)
        if y + ROW_H > lay.y + lay.height:
            break
        x = lay.x + 8 + 12 * row.depth
        if row.group:
            tri = ([(x, y + 5), (x + 8, y + 9), (x, y + 13)] if row.folded
                   else [(x, y + 6), (x + 8, y + 6), (x + 4, y + 12)])
            pr.polygon(surface, theme.text_dim, tri, True)
        label = "summary" if row.joint is None else row.joint
        if row.folded:
            label += f" (+{len(row.covers) - 1})"
        pr.text(surface, label, (x + 12, y + ROW_H // 2), TEXT,
                theme.label if row.joint is not None else theme.text_dim, anchor="midleft")


def _keys(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout, theme: Theme,
          start: float, span: float, moving: bool) -> None:
    """The key marks: those that stay put (``moving`` False) or the dragged ones where they
    go, their old places faint (``moving`` True)."""
    table = key_table(ts.timeline)
    column = {n: k for k, n in enumerate(ts.arm.tree.names)}
    chosen = np.zeros_like(table.mask)
    for i, n in ts.sheet.selection:
        chosen[i, column[n]] = True
    drag = ts.sheet.drag
    offset = drag.offset if drag is not None and drag.kind is SheetDragKind.MOVE else 0.0
    xs = lay.axis_x0 + (table.times - start) / max(span, 1e-9) * lay.axis_width
    moved_xs = xs + offset / max(span, 1e-9) * lay.axis_width
    xs_int, moved_int = xs.astype(int), moved_xs.astype(int)
    x_lo, x_hi = lay.axis_x0 - 6, lay.axis_x0 + lay.axis_width + 6
    plain = diamond(theme.link, 5, theme.link_edge)
    picked = diamond(theme.selected, 6, theme.link_edge)
    partial = diamond(mix(theme.panel, theme.link, 0.45), 4, theme.link_edge)
    ghost = diamond(mix(theme.panel, theme.selected, 0.35), 4, theme.panel_edge)
    bottom = lay.y + lay.height
    blits: list[tuple[pygame.Surface, tuple[int, int]]] = []
    for k, row in enumerate(rows(ts)):
        mid = lay.row_y(k) + ROW_H // 2
        if mid + 6 > bottom:
            break
        cols = [column[n] for n in row.covers]
        sets = table.mask[:, cols]
        some, every = sets.any(axis=1), sets.all(axis=1)
        picked_rows = chosen[:, cols].any(axis=1)
        shown = some & (xs >= x_lo) & (xs <= x_hi)
        if not moving:
            still = shown & ~picked_rows if offset else shown
            for image, which in ((plain, still & every & ~picked_rows),
                                 (partial, still & ~every & ~picked_rows),
                                 (picked, still & picked_rows)):
                r = image.get_width() // 2
                blits += [(image, (x - r, mid - r)) for x in xs_int[which].tolist()]
        elif offset:
            blits += [(ghost, (x - 4, mid - 4)) for x in xs_int[picked_rows & shown].tolist()]
            going = picked_rows & (moved_xs >= x_lo) & (moved_xs <= x_hi)
            blits += [(picked, (x - 6, mid - 6)) for x in moved_int[going].tolist()]
    surface.blits(blits, doreturn=False)


def _segments(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout, theme: Theme,
              start: float, span: float) -> None:
    """Holds as bars on the summary row."""
    mid = lay.row_y(0) + ROW_H // 2
    for key in ts.timeline.keys:
        if key.hold > 0:
            a = lay.time_to_x(key.time, start, span)
            b = lay.time_to_x(key.departure, start, span)
            pygame.draw.line(surface, theme.label, (round(a), mid), (round(b), mid), 4)


def _static(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout, theme: Theme) -> None:
    """Everything that stays while the playhead moves or keys are dragged."""
    start, span = window(ts)
    rect = pygame.Rect(lay.x, lay.y, lay.dope_width, lay.height)
    pygame.draw.rect(surface, theme.panel, rect)
    pygame.draw.line(surface, theme.panel_edge, rect.topleft, rect.topright)
    for k in range(0, len(rows(ts)), 2):  # every other row a shade lighter
        y = lay.row_y(k)
        if y < lay.y + lay.height:
            h = min(ROW_H, lay.y + lay.height - y)
            pygame.draw.rect(surface, mix(theme.panel, theme.panel_edge, 0.45),
                             (lay.x, y, lay.dope_width, h))
    if ts.sheet.focused:
        pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.5), rect, 1)
    pr.text(surface, "dope sheet", (lay.x + 8, lay.y + 3), TEXT - 2,
            theme.selected if ts.sheet.focused else theme.text_dim)
    pr.text(surface, "markers", (lay.x + 8, lay.marker_y + 1), TEXT - 4, theme.text_dim)
    surface.set_clip(pygame.Rect(lay.axis_x0 - 7, lay.y, lay.axis_width + 14, lay.height))
    _ruler(surface, ts, lay, theme, start, span)
    _markers(surface, ts, lay, theme, start, span)
    _segments(surface, ts, lay, theme, start, span)
    _keys(surface, ts, lay, theme, start, span, moving=False)
    surface.set_clip(None)
    _names(surface, ts, lay, theme)
    pygame.draw.line(surface, theme.panel_edge, (lay.x + NAMES_W - 4, lay.y + RULER_H),
                     (lay.x + NAMES_W - 4, lay.y + lay.height))
    if len(ts.timeline) == 0:
        pr.text(surface, "no keys yet: I keys the pose at the playhead", (lay.axis_x0 + 8,
                lay.rows_y + MARKER_H), TEXT, theme.text_dim)


_LAYER = Layer()


def draw_dope_sheet(surface: pygame.Surface, ts: TimelineState, lay: SheetLayout,
                    theme: Theme) -> None:
    """Draw the dope sheet for ``ts`` into the left part of ``lay``'s rectangle: the keys
    from a cached layer, the dragged keys, a box and the playhead over it."""
    start, span = window(ts)
    drag = ts.sheet.drag
    dragging = drag is not None and drag.kind is SheetDragKind.MOVE and drag.offset != 0
    sheet = ts.sheet
    key = (ts.timeline, sheet.selection, sheet.collapsed, start, span, lay.width, lay.height,
           lay.curves, ts.markers, ts.transport, ts.duration, sheet.focused, dragging, theme)
    local = SheetLayout(0, 0, lay.width, lay.height, lay.curves)
    layer = _LAYER.get(key, (lay.dope_width, lay.height),
                       lambda target: _static(target, ts, local, theme))
    surface.blit(layer, (lay.x, lay.y))
    clip = surface.get_clip()
    surface.set_clip(pygame.Rect(lay.axis_x0 - 7, lay.y, lay.axis_width + 14, lay.height))
    if dragging:
        _keys(surface, ts, lay, theme, start, span, moving=True)
    if drag is not None and drag.kind is SheetDragKind.BOX:
        box = pygame.Rect(min(drag.x0, drag.x), min(drag.y0, drag.y), abs(drag.x - drag.x0),
                          abs(drag.y - drag.y0))
        pygame.draw.rect(surface, theme.selected, box, 1)
    x = lay.time_to_x(ts.playhead, start, span)
    pygame.draw.line(surface, theme.target, (round(x), lay.y + 2), (round(x), lay.y + lay.height))
    surface.set_clip(clip)
