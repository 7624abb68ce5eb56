"""The pointer on the dope sheet and the curves view: presses select, box, scrub, grab keys or
key points or pan; motion drags; release ends the drag (one undo step for moved keys); the wheel
zooms or pans the time axis. No pygame."""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import ModelError
from robopose.ui.timeline import dope_cells as dc
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline.curves_edit import move_handle, press_handle
from robopose.ui.timeline.curves_geometry import key_points
from robopose.ui.timeline.dope_base import (
    cells_at,
    cells_in_box,
    marker_at,
    rows,
    sheet_with,
    toggle_group,
    window,
    with_selection,
)
from robopose.ui.timeline.dope_layout import KEY_HIT_PX, SheetLayout, curves_layout
from robopose.ui.timeline.dope_state import (
    FRAME_S,
    MAX_VIEW_SPAN,
    MIN_VIEW_SPAN,
    SheetDrag,
    SheetDragKind,
    TimeView,
)
from robopose.ui.timeline.state import TimelineState, clamp_playhead, edited

SNAP_PX = 8.0  # [px] a dragged key this close to another key's time lands on it


# -- the pointer -----------------------------------------------------------------------------


def press(ts: TimelineState, c: dk.SheetPress) -> TimelineState:
    lay = c.layout
    ts = sheet_with(ts, focused=True)
    start, span = window(ts)
    t = lay.x_to_time(c.x, start, span)
    if c.middle:
        drag = SheetDrag(SheetDragKind.PAN, c.x, c.y, t, ts.animation, view_start=start)
        return sheet_with(ts, drag=drag, view=TimeView(start, span))
    if lay.in_curves(c.x, c.y):
        handle = press_handle(ts, c)
        return handle if handle is not None else press_curves(ts, c)
    if c.y < lay.rows_y or c.x < lay.axis_x0:
        return _press_margin(ts, lay, c, t)
    cells = cells_at(ts, lay, c.x, c.y)
    playing = replace(ts.playback, playing=False)
    if not cells:
        drag = SheetDrag(SheetDragKind.BOX, c.x, c.y, t, ts.animation, ts.sheet.selection,
                         c.x, c.y, additive=c.shift)
        return with_selection(ts, ts.sheet.selection if c.shift else frozenset(), drag=drag)
    selection = ts.sheet.selection
    if c.shift:
        selection = selection - cells if cells <= selection else selection | cells
    elif not cells <= selection:
        selection = cells
    index = min(i for i, _ in cells)
    anchor = ts.timeline[index].time
    if not cells <= selection:  # shift-click took them out: nothing to drag
        return with_selection(ts, selection)
    drag = SheetDrag(SheetDragKind.MOVE, c.x, c.y, t, ts.animation, selection, c.x, c.y,
                     anchor=anchor)
    return replace(with_selection(ts, selection, drag=drag), playhead=clamp_playhead(ts, anchor),
                   playback=playing)


def _press_margin(ts: TimelineState, lay: SheetLayout, c: dk.SheetPress,
                  t: float) -> TimelineState:
    """A press on the ruler or marker lane (scrub; a marker: to it) or on the names."""
    if c.x >= lay.axis_x0:
        k = marker_at(ts, lay, c.x) if c.y >= lay.marker_y else None
        if k is not None:
            t = ts.markers[k].time
        drag = SheetDrag(SheetDragKind.PLAYHEAD, c.x, c.y, t, ts.animation)
        return replace(sheet_with(ts, drag=drag), playhead=clamp_playhead(ts, t))
    shown = rows(ts)
    k = lay.row_at(c.y, len(shown))
    if k is None:
        return ts
    row = shown[k]
    if row.group and row.joint is not None and c.x < lay.x + 18 + 12 * row.depth:
        return toggle_group(ts, row.joint)
    cells = frozenset((i, n) for i in range(len(ts.timeline)) for n in row.covers
                      if n in ts.timeline.resolved(i))
    selection = ts.sheet.selection | cells if c.shift else cells
    return with_selection(ts, selection)


def _snapped(ts: TimelineState, lay: SheetLayout, anchor: float, wanted: float,
             moving: frozenset[int]) -> float:
    """``wanted`` [s] on the frame grid, or on another key's time within :data:`SNAP_PX`."""
    span = window(ts)[1]
    tolerance = SNAP_PX / lay.axis_width * span
    others = [k.time for i, k in enumerate(ts.sheet.drag.before.timeline.keys)  # type: ignore[union-attr]
              if i not in moving]
    near = min(others, key=lambda t: abs(t - wanted), default=None)
    if near is not None and abs(near - wanted) <= tolerance:
        return near
    return max(0.0, round(wanted / FRAME_S) * FRAME_S)


def motion(ts: TimelineState, c: dk.SheetMotion) -> TimelineState:
    drag = ts.sheet.drag
    if drag is None:
        return ts
    lay = c.layout
    start, span = window(ts)
    if drag.kind is SheetDragKind.HANDLE:
        return move_handle(ts, drag, c.x, c.y)
    drag = replace(drag, x=c.x, y=c.y)
    if drag.kind is SheetDragKind.PAN:
        shift = (c.x - drag.x0) / lay.axis_width * span
        view = TimeView(max(0.0, drag.view_start - shift), span)
        return sheet_with(ts, drag=drag, view=view)
    t = lay.x_to_time(c.x, start, span)
    if drag.kind is SheetDragKind.CURVE or (drag.kind is SheetDragKind.PLAYHEAD
                                            and lay.in_curves(drag.x0, drag.y0)):
        cl = curves_layout(lay, ts.sheet.derivatives)
        t = cl.x_to_time(c.x, start, span) if cl is not None else t
    if drag.kind is SheetDragKind.PLAYHEAD:
        return replace(sheet_with(ts, drag=drag), playhead=clamp_playhead(ts, t))
    if drag.kind is SheetDragKind.BOX:
        boxed = cells_in_box(ts, lay, drag.x0, drag.y0, c.x, c.y)
        return with_selection(ts, (drag.selection | boxed) if drag.additive else boxed, drag=drag)
    wanted = drag.anchor + (t - drag.t0)
    moving = frozenset(i for i, _ in drag.selection)
    wanted = max(0.0, wanted) if c.alt else _snapped(ts, lay, drag.anchor, wanted, moving)
    if drag.kind is SheetDragKind.MOVE:
        # Drawn where they go; moved on release (rebuilding 200 keys' curves every frame
        # would cost more than a frame).
        return replace(sheet_with(ts, drag=replace(drag, offset=wanted - drag.anchor),
                              snapping=not c.alt),
                       message=f"keys {wanted - drag.anchor:+.3f} s (release to move them)")
    cell = next(iter(drag.selection))
    lo, hi = ts.arm.tree.limits(drag.joint)
    values = {cell: min(max(drag.value0 - (c.y - drag.y0) * drag.units_per_px, lo), hi)}
    try:
        timeline, moved = dc.move_cells(drag.before.timeline, drag.selection,
                                        wanted - drag.anchor, values)
    except ModelError:
        return sheet_with(ts, drag=drag, snapping=not c.alt)  # would overlap a hold: stays put
    # No pre-flight while dragging: the marks come back on release.
    ts = replace(ts, animation=drag.before.with_timeline(timeline),
                 message=f"{drag.joint} = {values[cell]:.3f} at {wanted:.2f} s")
    return with_selection(ts, moved, drag=drag, snapping=not c.alt)


def release(ts: TimelineState) -> TimelineState:
    drag = ts.sheet.drag
    if drag is None:
        return ts
    ts = sheet_with(ts, drag=None)
    if drag.kind is SheetDragKind.MOVE:
        if drag.offset == 0.0:
            return ts
        try:
            timeline, moved = dc.move_cells(ts.timeline, drag.selection, drag.offset)
        except ModelError:
            return replace(ts, message=f"cannot move the keys {drag.offset:+.2f} s: a key "
                                       "would overlap a neighbour's hold")
        count = len(drag.selection)
        return edited(with_selection(ts, moved), ts.animation.with_timeline(timeline),
                      f"moved {count} key(s) {drag.offset:+.3f} s")
    if drag.kind in (SheetDragKind.CURVE, SheetDragKind.HANDLE):
        return edited(ts, ts.animation, ts.message, before=drag.before)
    return ts


def wheel(ts: TimelineState, c: dk.SheetWheel) -> TimelineState:
    start, span = window(ts)
    lay = c.layout
    if c.pan:
        view = TimeView(max(0.0, start - 0.1 * c.steps * span), span)
    else:
        new_span = min(max(span * 0.8 ** c.steps, MIN_VIEW_SPAN), MAX_VIEW_SPAN)
        at = lay.x_to_time(c.x, start, span)
        fraction = (c.x - lay.axis_x0) / lay.axis_width
        view = TimeView(max(0.0, at - fraction * new_span), new_span)
    return sheet_with(ts, view=view)


def press_curves(ts: TimelineState, c: dk.SheetPress) -> TimelineState:
    """A press in the curves view: on a key point drags its time and value, else scrubs."""
    start, span = window(ts)
    hit = None
    for cell, px, py, value, per_px, t in key_points(ts, c.layout, c.joints, start, span):
        if abs(px - c.x) <= KEY_HIT_PX and abs(py - c.y) <= KEY_HIT_PX:
            hit = (cell, t, value, per_px)
            break
    if hit is None:
        cl = curves_layout(c.layout, ts.sheet.derivatives)
        t = cl.x_to_time(c.x, start, span) if cl is not None else ts.playhead
        drag = SheetDrag(SheetDragKind.PLAYHEAD, c.x, c.y, t, ts.animation)
        return replace(sheet_with(ts, drag=drag), playhead=clamp_playhead(ts, t))
    cell, t, value, per_px = hit
    cl = curves_layout(c.layout, ts.sheet.derivatives)
    under = cl.x_to_time(c.x, start, span) if cl is not None else t
    drag = SheetDrag(SheetDragKind.CURVE, c.x, c.y, under, ts.animation, frozenset({cell}),
                     c.x, c.y, anchor=t, value0=value, joint=cell[1], units_per_px=per_px)
    return replace(with_selection(ts, frozenset({cell}), drag=drag),
                   playback=replace(ts.playback, playing=False))


