"""What the dope sheet shows and what lies under a pixel: the shown time, the rows, the
selection's bookkeeping, keys and markers under the pointer. No pygame."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from robopose.ui.timeline.dope_cells import key_table
from robopose.ui.timeline.dope_layout import KEY_HIT_PX, Row, SheetLayout, rows_of
from robopose.ui.timeline.dope_state import (
    Cell,
)
from robopose.ui.timeline.state import TimelineState


def window(ts: TimelineState) -> tuple[float, float]:
    """The shown stretch of time: (start, span) [s]."""
    view = ts.sheet.view
    if view.span is None:
        return 0.0, ts.span()
    return view.start, view.span


def rows(ts: TimelineState) -> tuple[Row, ...]:
    return rows_of(ts.arm.tree, ts.sheet.collapsed)


def sheet_with(ts: TimelineState, **changes: object) -> TimelineState:
    """``ts`` with its sheet state changed."""
    return replace(ts, sheet=replace(ts.sheet, **changes))  # type: ignore[arg-type]


def with_selection(ts: TimelineState, selection: frozenset[Cell], **changes: object) -> TimelineState:
    """``ts`` with the sheet's ``selection`` (the strip's selected key: its first key)."""
    first = min((i for i, _ in selection), default=ts.selected)
    return replace(sheet_with(ts, selection=selection, **changes), selected=first)


# -- what is under the pointer ---------------------------------------------------------------


def cells_at(ts: TimelineState, lay: SheetLayout, x: float, y: float) -> frozenset[Cell]:
    """The cells of the key nearest (x, y) on its row, within :data:`KEY_HIT_PX`."""
    shown = rows(ts)
    k = lay.row_at(y, len(shown))
    if k is None or not len(ts.timeline):
        return frozenset()
    row, table = shown[k], key_table(ts.timeline)
    names = ts.arm.tree.names
    cols = [names.index(n) for n in row.covers]
    start, span = window(ts)
    distance = np.abs(lay.axis_x0 + (table.times - start) / span * lay.axis_width - x)
    distance[~table.mask[:, cols].any(axis=1)] = np.inf
    best = int(np.argmin(distance))
    if distance[best] > KEY_HIT_PX:
        return frozenset()
    return frozenset((best, n) for n, col in zip(row.covers, cols) if table.mask[best, col])


def cells_in_box(ts: TimelineState, lay: SheetLayout, x0: float, y0: float, x1: float,
                 y1: float) -> frozenset[Cell]:
    """The cells whose key marks lie in the box between the two corners [px]."""
    shown = rows(ts)
    start, span = window(ts)
    t_lo, t_hi = sorted((lay.x_to_time(x0, start, span), lay.x_to_time(x1, start, span)))
    lo, hi = sorted((y0, y1))
    picked = [row for k, row in enumerate(shown)
              if lo <= lay.row_y(k) + 9 <= hi or lay.row_at(lo, len(shown)) == k]
    if not picked or not len(ts.timeline):
        return frozenset()
    table = key_table(ts.timeline)
    names = ts.arm.tree.names
    inside = np.nonzero((table.times >= t_lo) & (table.times <= t_hi))[0]
    return frozenset((int(i), n) for row in picked for n in row.covers for i in inside
                     if table.mask[i, names.index(n)])


def marker_at(ts: TimelineState, lay: SheetLayout, x: float) -> int | None:
    start, span = window(ts)
    near = [(abs(lay.time_to_x(m.time, start, span) - x), k) for k, m in enumerate(ts.markers)]
    best = min(near, default=None)
    return best[1] if best is not None and best[0] <= KEY_HIT_PX else None


def toggle_group(ts: TimelineState, joint: str) -> TimelineState:
    collapsed = ts.sheet.collapsed
    folded = joint not in collapsed
    collapsed = collapsed | {joint} if folded else collapsed - {joint}
    return replace(sheet_with(ts, collapsed=collapsed),
                   message=f"{joint}'s branch {'folded' if folded else 'unfolded'}")
