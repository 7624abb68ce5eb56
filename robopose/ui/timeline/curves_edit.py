"""Tangents in the curves view: a selected key's handles where a smooth segment makes them act,
dragged to set the slope, and the tangent mode cycled (auto-clamped, aligned, free, vector, as
Blender names them) through :meth:`robopose.motion.Timeline.with_tangent`. No pygame.

Dragging a handle of an auto-clamped or vector tangent makes it aligned (both sides turn
together, the curve stays smooth through the key); a free tangent's sides move apart.
"""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import ModelError
from robopose.motion import TangentMode
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline.curves_data import value_range
from robopose.ui.timeline.curves_geometry import handle_points
from robopose.ui.timeline.dope_base import sheet_with, window
from robopose.ui.timeline.dope_layout import KEY_HIT_PX, curves_layout
from robopose.ui.timeline.dope_state import SheetDrag, SheetDragKind
from robopose.ui.timeline.state import TimelineState, edited

MODES = (TangentMode.AUTO_CLAMPED, TangentMode.ALIGNED, TangentMode.FREE, TangentMode.VECTOR)


def press_handle(ts: TimelineState, c: dk.SheetPress) -> TimelineState | None:
    """A press on a tangent handle starts dragging it; None when no handle is there."""
    start, span = window(ts)
    for cell, side, kx, ky, hx, hy in handle_points(ts, c.layout, c.joints, start, span):
        if abs(hx - c.x) <= KEY_HIT_PX and abs(hy - c.y) <= KEY_HIT_PX:
            cl = curves_layout(c.layout, ts.sheet.derivatives)
            assert cl is not None
            lo, hi = value_range(ts.arm, c.joints, ts.timeline)
            height = cl.graphs()[0][1]
            drag = SheetDrag(SheetDragKind.HANDLE, kx, ky, 0.0, ts.animation, frozenset({cell}),
                             c.x, c.y, joint=cell[1], units_per_px=(hi - lo) / height,
                             side=side, px_per_s=cl.axis_width / span)
            return replace(sheet_with(ts, drag=drag), playback=replace(ts.playback,
                                                                       playing=False))
    return None


def move_handle(ts: TimelineState, drag: SheetDrag, x: float, y: float) -> TimelineState:
    """The dragged handle pointing at (x, y) [px]: the slope on its side set."""
    (index, joint), = drag.selection
    dx = (x - drag.x0) * drag.side
    dx = max(dx, 1.0) * drag.side  # a handle stays on its own side of the key
    slope = -(y - drag.y0) * drag.units_per_px / (dx / drag.px_per_s)
    before = drag.before.timeline
    mode = before[index].tangents.mode(joint)
    mode = TangentMode.FREE if mode is TangentMode.FREE else TangentMode.ALIGNED
    given = {"in_slope": slope} if drag.side < 0 else {"out_slope": slope}
    try:
        timeline = before.with_tangent(index, joint, mode, **given)
    except ModelError as exc:
        return replace(ts, message=str(exc))
    return replace(ts, animation=drag.before.with_timeline(timeline),
                   sheet=replace(ts.sheet, drag=replace(drag, x=x, y=y)),
                   message=f"{joint} at key {index}: {mode.value} tangent, slope {slope:.3f}/s")


def cycle_tangent(ts: TimelineState) -> TimelineState:
    """The selected keys' tangents to the next mode after the first one's."""
    cells = sorted(ts.sheet.selection)
    if not cells:
        return replace(ts, message="select keys first (their tangents change)")
    timeline = ts.timeline
    first = timeline[cells[0][0]].tangents.mode(cells[0][1])
    mode = MODES[(MODES.index(first) + 1) % len(MODES)]
    try:
        for index, joint in cells:
            timeline = timeline.with_tangent(index, joint, mode)
    except ModelError as exc:
        return replace(ts, message=str(exc))
    return edited(ts, ts.animation.with_timeline(timeline),
                  f"{len(cells)} key(s): {mode.value.replace('_', '-')} tangents")
