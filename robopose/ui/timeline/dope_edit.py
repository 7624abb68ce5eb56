"""``apply_sheet(state, command) -> state``: the dope sheet, the curves view and the transport,
no pygame (the commands are in :mod:`robopose.ui.timeline.dope_commands`).

Selecting, boxing, panning and zooming change only the sheet's state; moving keys, copying
them in, deleting them and marker edits are one undo step each on the timeline's history. While
keys are dragged the pre-flight marks wait for the release (one check per drag, not per frame).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from robopose.errors import ModelError
from robopose.motion import Interpolation, Timeline
from robopose.ui.timeline import dope_cells as dc
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline.curves_geometry import key_points
from robopose.ui.timeline.dope_cells import key_table
from robopose.ui.timeline.dope_layout import KEY_HIT_PX, Row, SheetLayout, curves_layout, rows_of
from robopose.ui.timeline.dope_state import (
    FRAME_S,
    MAX_VIEW_SPAN,
    MIN_VIEW_SPAN,
    Cell,
    Marker,
    SheetDrag,
    SheetDragKind,
    TimeView,
)
from robopose.ui.timeline.state import HISTORY_LIMIT, TimelineState, clamp_playhead, edited
from robopose.ui.timeline.transport import Transport, step_frames, with_point

SNAP_PX = 8.0  # [px] a dragged key this close to another key's time lands on it
DUPLICATE_GAP = 0.5  # [s] between the selection and its duplicate
_CYCLE = (Interpolation.SMOOTH, Interpolation.EASE, Interpolation.LINEAR, Interpolation.STEP)


def window(ts: TimelineState) -> tuple[float, float]:
    """The shown stretch of time: (start, span) [s]."""
    view = ts.sheet.view
    if view.span is None:
        return 0.0, ts.span()
    return view.start, view.span


def rows(ts: TimelineState) -> tuple[Row, ...]:
    return rows_of(ts.arm.tree, ts.sheet.collapsed)


def _sheet(ts: TimelineState, **changes: object) -> TimelineState:
    return replace(ts, sheet=replace(ts.sheet, **changes))  # type: ignore[arg-type]


def _selected(ts: TimelineState, selection: frozenset[Cell], **changes: object) -> TimelineState:
    """``ts`` with the sheet's ``selection`` (the strip's selected key: its first key)."""
    first = min((i for i, _ in selection), default=ts.selected)
    return replace(_sheet(ts, selection=selection, **changes), selected=first)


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


# -- the pointer -----------------------------------------------------------------------------


def press(ts: TimelineState, c: dk.SheetPress) -> TimelineState:
    lay = c.layout
    ts = _sheet(ts, focused=True)
    start, span = window(ts)
    t = lay.x_to_time(c.x, start, span)
    if c.middle:
        drag = SheetDrag(SheetDragKind.PAN, c.x, c.y, t, ts.animation, view_start=start)
        return _sheet(ts, drag=drag, view=TimeView(start, span))
    if lay.in_curves(c.x, c.y):
        return press_curves(ts, c)
    if c.y < lay.rows_y or c.x < lay.axis_x0:
        return _press_margin(ts, lay, c, t)
    cells = cells_at(ts, lay, c.x, c.y)
    playing = replace(ts.playback, playing=False)
    if not cells:
        drag = SheetDrag(SheetDragKind.BOX, c.x, c.y, t, ts.animation, ts.sheet.selection,
                         c.x, c.y, additive=c.shift)
        return _selected(ts, ts.sheet.selection if c.shift else frozenset(), drag=drag)
    selection = ts.sheet.selection
    if c.shift:
        selection = selection - cells if cells <= selection else selection | cells
    elif not cells <= selection:
        selection = cells
    index = min(i for i, _ in cells)
    anchor = ts.timeline[index].time
    if not cells <= selection:  # shift-click took them out: nothing to drag
        return _selected(ts, selection)
    drag = SheetDrag(SheetDragKind.MOVE, c.x, c.y, t, ts.animation, selection, c.x, c.y,
                     anchor=anchor)
    return replace(_selected(ts, selection, drag=drag), playhead=clamp_playhead(ts, anchor),
                   playback=playing)


def _press_margin(ts: TimelineState, lay: SheetLayout, c: dk.SheetPress,
                  t: float) -> TimelineState:
    """A press on the ruler or marker lane (scrub; a marker: to it) or on the names."""
    if c.x >= lay.axis_x0:
        k = marker_at(ts, lay, c.x) if c.y >= lay.marker_y else None
        if k is not None:
            t = ts.markers[k].time
        drag = SheetDrag(SheetDragKind.PLAYHEAD, c.x, c.y, t, ts.animation)
        return replace(_sheet(ts, drag=drag), playhead=clamp_playhead(ts, t))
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
    return _selected(ts, selection)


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
    drag = replace(drag, x=c.x, y=c.y)
    if drag.kind is SheetDragKind.PAN:
        shift = (c.x - drag.x0) / lay.axis_width * span
        view = TimeView(max(0.0, drag.view_start - shift), span)
        return _sheet(ts, drag=drag, view=view)
    t = lay.x_to_time(c.x, start, span)
    if drag.kind is SheetDragKind.CURVE or (drag.kind is SheetDragKind.PLAYHEAD
                                            and lay.in_curves(drag.x0, drag.y0)):
        cl = curves_layout(lay, ts.sheet.derivatives)
        t = cl.x_to_time(c.x, start, span) if cl is not None else t
    if drag.kind is SheetDragKind.PLAYHEAD:
        return replace(_sheet(ts, drag=drag), playhead=clamp_playhead(ts, t))
    if drag.kind is SheetDragKind.BOX:
        boxed = cells_in_box(ts, lay, drag.x0, drag.y0, c.x, c.y)
        return _selected(ts, (drag.selection | boxed) if drag.additive else boxed, drag=drag)
    wanted = drag.anchor + (t - drag.t0)
    moving = frozenset(i for i, _ in drag.selection)
    wanted = max(0.0, wanted) if c.alt else _snapped(ts, lay, drag.anchor, wanted, moving)
    if drag.kind is SheetDragKind.MOVE:
        # Drawn where they go; moved on release (rebuilding 200 keys' curves every frame
        # would cost more than a frame).
        return replace(_sheet(ts, drag=replace(drag, offset=wanted - drag.anchor),
                              snapping=not c.alt),
                       message=f"keys {wanted - drag.anchor:+.3f} s (release to move them)")
    cell = next(iter(drag.selection))
    lo, hi = ts.arm.tree.limits(drag.joint)
    values = {cell: min(max(drag.value0 - (c.y - drag.y0) * drag.units_per_px, lo), hi)}
    try:
        timeline, moved = dc.move_cells(drag.before.timeline, drag.selection,
                                        wanted - drag.anchor, values)
    except ModelError:
        return _sheet(ts, drag=drag, snapping=not c.alt)  # would overlap a hold: stays put
    # No pre-flight while dragging: the marks come back on release.
    ts = replace(ts, animation=drag.before.with_timeline(timeline),
                 message=f"{drag.joint} = {values[cell]:.3f} at {wanted:.2f} s")
    return _selected(ts, moved, drag=drag, snapping=not c.alt)


def release(ts: TimelineState) -> TimelineState:
    drag = ts.sheet.drag
    if drag is None:
        return ts
    ts = _sheet(ts, drag=None)
    if drag.kind is SheetDragKind.MOVE:
        if drag.offset == 0.0:
            return ts
        try:
            timeline, moved = dc.move_cells(ts.timeline, drag.selection, drag.offset)
        except ModelError:
            return replace(ts, message=f"cannot move the keys {drag.offset:+.2f} s: a key "
                                       "would overlap a neighbour's hold")
        count = len(drag.selection)
        return edited(_selected(ts, moved), ts.animation.with_timeline(timeline),
                      f"moved {count} key(s) {drag.offset:+.3f} s")
    if drag.kind is SheetDragKind.CURVE:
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
    return _sheet(ts, view=view)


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
        return replace(_sheet(ts, drag=drag), playhead=clamp_playhead(ts, t))
    cell, t, value, per_px = hit
    cl = curves_layout(c.layout, ts.sheet.derivatives)
    under = cl.x_to_time(c.x, start, span) if cl is not None else t
    drag = SheetDrag(SheetDragKind.CURVE, c.x, c.y, under, ts.animation, frozenset({cell}),
                     c.x, c.y, anchor=t, value0=value, joint=cell[1], units_per_px=per_px)
    return replace(_selected(ts, frozenset({cell}), drag=drag),
                   playback=replace(ts.playback, playing=False))


# -- keys ------------------------------------------------------------------------------------


def _commit(ts: TimelineState, timeline: Timeline, selection: frozenset[Cell],
            message: str) -> TimelineState:
    return edited(_selected(ts, selection), ts.animation.with_timeline(timeline), message)


def _need_selection(ts: TimelineState) -> TimelineState | None:
    if ts.sheet.selection:
        return None
    return replace(ts, message="select keys in the dope sheet first (click, Shift+click, box)")


def copy_keys(ts: TimelineState) -> TimelineState:
    if (refused := _need_selection(ts)) is not None:
        return refused
    copied = dc.copy_cells(ts.timeline, ts.sheet.selection)
    return replace(_sheet(ts, copied=copied), message=f"copied {len(copied)} key(s)")


def delete_keys(ts: TimelineState, what: str = "deleted") -> TimelineState:
    if (refused := _need_selection(ts)) is not None:
        return refused
    count = len(ts.sheet.selection)
    timeline = dc.delete_cells(ts.timeline, ts.sheet.selection)
    return _commit(ts, timeline, frozenset(), f"{what} {count} key(s)")


def cut_keys(ts: TimelineState) -> TimelineState:
    if (refused := _need_selection(ts)) is not None:
        return refused
    return delete_keys(copy_keys(ts), "cut")


def paste_keys(ts: TimelineState, at: float | None = None, what: str = "pasted") -> TimelineState:
    copied = ts.sheet.copied
    if not copied:
        return replace(ts, message="nothing copied yet (Ctrl+C in the dope sheet)")
    at = ts.playhead if at is None else at
    try:
        timeline, cells = dc.paste_cells(ts.timeline, copied, at)
    except ModelError as exc:
        return replace(ts, message=f"cannot paste at {at:.2f} s: {exc}")
    return _commit(ts, timeline, cells, f"{what} {len(copied)} key(s) at {at:.2f} s")


def duplicate_keys(ts: TimelineState) -> TimelineState:
    if (refused := _need_selection(ts)) is not None:
        return refused
    times = [ts.timeline[i].time for i in dc.key_indices(ts.sheet.selection)]
    at = min(times) + (max(times) - min(times)) + DUPLICATE_GAP
    copied = ts.sheet.copied
    out = paste_keys(_sheet(copy_keys(ts), copied=dc.copy_cells(ts.timeline, ts.sheet.selection)),
                     at, "duplicated")
    return _sheet(out, copied=copied)


def select_all(ts: TimelineState) -> TimelineState:
    every = frozenset(dc.cells_of(ts.timeline))
    return _selected(ts, frozenset() if ts.sheet.selection == every else every)


def set_selection_interpolation(ts: TimelineState,
                                interpolation: Interpolation | None) -> TimelineState:
    """The interpolation of the segment after each key frame of the selection (without one
    given: the next after the first key's in the cycle)."""
    indices = dc.key_indices(ts.sheet.selection)
    current = ts.timeline[indices[0]].interpolation
    new = interpolation or _CYCLE[(_CYCLE.index(current) + 1) % len(_CYCLE)]
    timeline = ts.timeline
    for i in indices:
        timeline = timeline.set_interpolation(i, new)
    return edited(ts, ts.animation.with_timeline(timeline),
                  f"{len(indices)} key frame(s): {new.value}")


def set_selection_hold(ts: TimelineState, hold: float) -> TimelineState:
    """Each key frame of the selection holding ``hold`` [s] (later keys shift)."""
    timeline = ts.timeline
    indices = dc.key_indices(ts.sheet.selection)
    try:
        for i in indices:
            timeline = timeline.set_hold(i, hold)
    except ModelError as exc:
        return replace(ts, message=str(exc))
    return edited(ts, ts.animation.with_timeline(timeline),
                  f"{len(indices)} key frame(s) hold {float(hold):.2f} s (later keys shift)")


def toggle_group(ts: TimelineState, joint: str) -> TimelineState:
    collapsed = ts.sheet.collapsed
    folded = joint not in collapsed
    collapsed = collapsed | {joint} if folded else collapsed - {joint}
    return replace(_sheet(ts, collapsed=collapsed),
                   message=f"{joint}'s branch {'folded' if folded else 'unfolded'}")


# -- markers ---------------------------------------------------------------------------------


def marked(ts: TimelineState, markers: tuple[Marker, ...], message: str) -> TimelineState:
    """``ts`` with ``markers`` (in time order), as one undo step."""
    markers = tuple(sorted(markers, key=lambda m: m.time))
    return replace(ts, markers=markers, undo=(*ts.undo, ts.animation)[-HISTORY_LIMIT:],
                   marker_undo=(*ts.marker_undo, ts.markers)[-HISTORY_LIMIT:], redo=(),
                   marker_redo=(), message=message)


def nearest_marker(ts: TimelineState) -> int | None:
    return min(range(len(ts.markers)), key=lambda k: abs(ts.markers[k].time - ts.playhead),
               default=None)


def nearest(ts: TimelineState) -> Marker | None:
    """The marker nearest the playhead (what F8 renames), if any."""
    k = nearest_marker(ts)
    return ts.markers[k] if k is not None else None


def add_marker(ts: TimelineState) -> TimelineState:
    names = {m.name for m in ts.markers}
    name = next(f"m{k}" for k in range(1, len(names) + 2) if f"m{k}" not in names)
    return marked(ts, (*ts.markers, Marker(ts.playhead, name)),
                  f"marker {name!r} at {ts.playhead:.2f} s (F8 renames it)")


def rename_marker(ts: TimelineState, name: str) -> TimelineState:
    k = nearest_marker(ts)
    if k is None:
        return replace(ts, message="no marker to rename (Ctrl+M adds one at the playhead)")
    if not name.strip():
        return replace(ts, message="a marker needs a name")
    old = ts.markers[k]
    markers = tuple(replace(m, name=name.strip()) if j == k else m for j, m in enumerate(ts.markers))
    return marked(ts, markers, f"marker {old.name!r} is {name.strip()!r} now")


def delete_marker(ts: TimelineState) -> TimelineState:
    k = nearest_marker(ts)
    if k is None:
        return replace(ts, message="no marker to delete")
    gone = ts.markers[k]
    return marked(ts, ts.markers[:k] + ts.markers[k + 1:], f"deleted marker {gone.name!r}")


# -- the transport ---------------------------------------------------------------------------


def step_frame(ts: TimelineState, frames: int) -> TimelineState:
    t = clamp_playhead(ts, step_frames(ts.playhead, frames))
    return replace(ts, playhead=t, playback=replace(ts.playback, playing=False),
                   message=f"frame {round(t / FRAME_S)} ({t:.3f} s)")


def set_range_point(ts: TimelineState, loop: bool, out: bool) -> TimelineState:
    transport = with_point(ts.transport, loop, out, ts.playhead)
    what = ("loop" if loop else "play") + " range " + ("out" if out else "in")
    lo, hi = (transport.loop_range if loop else transport.play_range)(ts.duration)
    return replace(ts, transport=transport,
                   message=f"{what} point at {ts.playhead:.2f} s: {lo:.2f}-{hi:.2f} s")


# -- dispatch --------------------------------------------------------------------------------


def apply_sheet(ts: TimelineState, command: dk.SheetCommand) -> TimelineState:
    """The timeline state after a dope sheet, curves view or transport command."""
    match command:
        case dk.ToggleSheet():
            shown = not ts.sheet_shown
            return replace(_sheet(ts, shown=shown, focused=shown and ts.sheet.focused),
                           message="dope sheet " + ("shown" if shown else "hidden"))
        case dk.ToggleCurves():
            return replace(_sheet(ts, curves=not ts.sheet.curves, shown=True),
                           message="curves view " + ("off" if ts.sheet.curves else "on"))
        case dk.ToggleDerivatives():
            return replace(_sheet(ts, derivatives=not ts.sheet.derivatives),
                           message="velocity and acceleration " +
                                   ("hidden" if ts.sheet.derivatives else "shown"))
        case dk.ToggleGroup(joint):
            return toggle_group(ts, joint)
        case dk.FocusSheet(focused):
            return _sheet(ts, focused=focused)
        case dk.SheetPress():
            return press(ts, command)
        case dk.SheetMotion():
            return motion(ts, command)
        case dk.SheetRelease():
            return release(ts)
        case dk.SheetWheel():
            return wheel(ts, command)
        case dk.FrameAll():
            return _sheet(ts, view=TimeView())
        case dk.SelectAllKeys():
            return select_all(ts)
        case dk.CopyKeys():
            return copy_keys(ts)
        case dk.CutKeys():
            return cut_keys(ts)
        case dk.PasteKeys():
            return paste_keys(ts)
        case dk.DuplicateKeys():
            return duplicate_keys(ts)
        case dk.DeleteKeys():
            return delete_keys(ts)
        case dk.AddMarker():
            return add_marker(ts)
        case dk.RenameMarker(name):
            return rename_marker(ts, name)
        case dk.DeleteMarker():
            return delete_marker(ts)
        case dk.StepFrame(frames):
            return step_frame(ts, frames)
        case dk.SetRangePoint(loop, out):
            return set_range_point(ts, loop, out)
        case dk.ClearRanges():
            return replace(ts, transport=Transport(), message="play and loop ranges cleared")
    raise TypeError(f"not a dope sheet command: {command!r}")

