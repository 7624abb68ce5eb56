"""Where the curves view puts things: which joints it shows and where their key points are
[px]. No pygame; the drawing (:mod:`robopose.ui.timeline.curves_view`) and the pointer
(:mod:`robopose.ui.timeline.dope_edit`) share it, so a key is grabbed where it is drawn."""

from __future__ import annotations

import numpy as np

from robopose.ui.timeline.curves_data import units_per_px, value_range
from robopose.ui.timeline.dope_cells import key_table
from robopose.ui.timeline.dope_layout import SheetLayout, curves_layout
from robopose.ui.timeline.dope_state import Cell, SheetDragKind
from robopose.ui.timeline.state import TimelineState

MAX_CURVES = 6  # joints drawn at once


def curve_joints(ts: TimelineState, fallback: str | None) -> tuple[str, ...]:
    """The joints the curves view shows: those of the selected keys, in tree order (at most
    :data:`MAX_CURVES`), else ``fallback`` (the joint selected in the editor)."""
    tree = ts.arm.tree
    chosen = {n for _, n in ts.sheet.selection}
    if chosen:
        return tuple(n for n in tree.independent if n in chosen)[:MAX_CURVES]
    if fallback is not None and fallback in tree:
        leader = tree.leader_of(fallback) or fallback
        return (leader,)
    return ()


def key_points(ts: TimelineState, lay: SheetLayout, joints: tuple[str, ...], start: float,
               span: float) -> list[tuple[Cell, float, float, float, float, float]]:
    """Each shown key of ``joints`` in the value graph: (cell, x, y [px], value, the graph's
    units per pixel, its time [s]), for keys within the shown time."""
    cl = curves_layout(lay, ts.sheet.derivatives)
    if cl is None or not joints:
        return []
    top, height = cl.graphs()[0]
    lo, hi = value_range(ts.arm, joints, ts.timeline)
    per_px = units_per_px(lo, hi, height)
    table = key_table(ts.timeline)
    names = ts.arm.tree.names
    drag = ts.sheet.drag
    moving = drag.selection if drag is not None and drag.kind is SheetDragKind.MOVE else ()
    offset = drag.offset if moving and drag is not None else 0.0
    out = []
    visible = (table.times >= start - 1e-9) & (table.times <= start + span + 1e-9)
    scale = cl.axis_width / max(span, 1e-9)
    for name in joints:
        col = names.index(name)
        keys = np.nonzero(visible & table.mask[:, col])[0]
        times = table.times[keys] + np.array([offset if (int(i), name) in moving else 0.0
                                              for i in keys])
        values = table.values[keys, col]
        xs = cl.axis_x0 + (times - start) * scale
        ys = top + height - (values - lo) / (hi - lo) * height
        out += [((i, name), x, y, v, per_px, t) for i, x, y, v, t in
                zip(keys.tolist(), xs.tolist(), ys.tolist(), values.tolist(), times.tolist())]
    return out


HANDLE_PX = 30.0  # [px] a tangent handle's length on screen


def handle_points(ts: TimelineState, lay: SheetLayout, joints: tuple[str, ...], start: float,
                  span: float) -> list[tuple[Cell, int, float, float, float, float]]:
    """The tangent handles of the selected keys of ``joints`` where a smooth segment makes
    them act: (cell, side -1 in / +1 out, key x, key y, handle x, handle y) [px]."""
    cl = curves_layout(lay, ts.sheet.derivatives)
    drag = ts.sheet.drag
    if cl is None or not joints or (drag is not None and drag.kind is SheetDragKind.MOVE):
        return []
    top, height = cl.graphs()[0]
    lo, hi = value_range(ts.arm, joints, ts.timeline)
    sx, sy = cl.axis_width / max(span, 1e-9), height / (hi - lo)
    timeline, out = ts.timeline, []
    for i, name in sorted(c for c in ts.sheet.selection if c[1] in joints):
        t = timeline[i].time
        if not start <= t <= start + span:
            continue
        arriving, leaving = timeline.shaped_sides(i, name)
        tangent = timeline.tangents(i, name)
        x = cl.time_to_x(t, start, span)
        y = top + height - (timeline.resolved(i)[name] - lo) * sy
        for side, shaped, slope in ((-1, arriving, tangent.in_slope),
                                    (1, leaving, tangent.out_slope)):
            if shaped:
                dx, dy = sx, -slope * sy
                norm = HANDLE_PX / max(float(np.hypot(dx, dy)), 1e-9)
                out.append(((i, name), side, x, y, x + side * dx * norm, y + side * dy * norm))
    return out
