"""Where the curves view puts things: which joints it shows and where their key points are
[px]. No pygame; the drawing (:mod:`robopose.ui.timeline.curves_view`) and the pointer
(:mod:`robopose.ui.timeline.dope_edit`) share it, so a key is grabbed where it is drawn."""

from __future__ import annotations

from robopose.ui.timeline.curves_data import to_y, units_per_px, value_range
from robopose.ui.timeline.dope_layout import SheetLayout, curves_layout
from robopose.ui.timeline.dope_state import Cell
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
    out = []
    timeline = ts.timeline
    for i, key in enumerate(timeline.keys):
        if not start - 1e-9 <= key.time <= start + span + 1e-9:
            continue
        pose = timeline.resolved(i)
        x = cl.time_to_x(key.time, start, span)
        for name in joints:
            if name in pose:
                value = pose[name]
                out.append(((i, name), x, float(to_y(value, lo, hi, top, height)), value,
                            per_px, key.time))
    return out
