"""``apply_sheet(state, command) -> state``: the dope sheet, the curves view and the transport,
no pygame (the commands are in :mod:`robopose.ui.timeline.dope_commands`).

Selecting, boxing, panning and zooming change only the sheet's state; moving keys, copying
them in, deleting them and marker edits are one undo step each on the timeline's history. While
keys are dragged the pre-flight marks wait for the release (one check per drag, not per frame).
"""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import ModelError
from robopose.motion import Interpolation, Marker, Timeline
from robopose.ui.timeline import dope_cells as dc
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline.curves_edit import cycle_tangent
from robopose.ui.timeline.dope_base import sheet_with, toggle_group, with_selection
from robopose.ui.timeline.dope_pointer import motion, press, release, wheel
from robopose.ui.timeline.dope_state import FRAME_S, Cell, TimeView
from robopose.ui.timeline.state import TimelineState, clamp_playhead, edited
from robopose.ui.timeline.transport import Transport, step_frames, with_point

DUPLICATE_GAP = 0.5  # [s] between the selection and its duplicate
_CYCLE = (Interpolation.SMOOTH, Interpolation.EASE, Interpolation.LINEAR, Interpolation.STEP)


# -- keys ------------------------------------------------------------------------------------


def _commit(ts: TimelineState, timeline: Timeline, selection: frozenset[Cell],
            message: str) -> TimelineState:
    return edited(with_selection(ts, selection), ts.animation.with_timeline(timeline), message)


def _need_selection(ts: TimelineState) -> TimelineState | None:
    if ts.sheet.selection:
        return None
    return replace(ts, message="select keys in the dope sheet first (click, Shift+click, box)")


def copy_keys(ts: TimelineState) -> TimelineState:
    if (refused := _need_selection(ts)) is not None:
        return refused
    copied = dc.copy_cells(ts.timeline, ts.sheet.selection)
    return replace(sheet_with(ts, copied=copied), message=f"copied {len(copied)} key(s)")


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
    out = paste_keys(sheet_with(copy_keys(ts), copied=dc.copy_cells(ts.timeline, ts.sheet.selection)),
                     at, "duplicated")
    return sheet_with(out, copied=copied)


def select_all(ts: TimelineState) -> TimelineState:
    every = frozenset(dc.cells_of(ts.timeline))
    return with_selection(ts, frozenset() if ts.sheet.selection == every else every)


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


# -- markers ---------------------------------------------------------------------------------


def marked(ts: TimelineState, markers: tuple[Marker, ...], message: str) -> TimelineState:
    """``ts`` with the animation's markers set to ``markers``, as one undo step."""
    return edited(ts, ts.animation.with_markers(markers), message)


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
    name = name.strip()
    if not name:
        return replace(ts, message="a marker needs a name")
    old = ts.markers[k]
    if name == old.name:
        return replace(ts, message=f"marker {name!r} keeps its name")
    if any(m.name == name for m in ts.markers):
        return replace(ts, message=f"there is a marker named {name!r} already; marker names "
                                   f"are unique")
    markers = tuple(m.renamed(name) if j == k else m for j, m in enumerate(ts.markers))
    return marked(ts, markers, f"marker {old.name!r} is {name!r} now")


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
            return replace(sheet_with(ts, shown=shown, focused=shown and ts.sheet.focused),
                           message="dope sheet " + ("shown" if shown else "hidden"))
        case dk.ToggleCurves():
            return replace(sheet_with(ts, curves=not ts.sheet.curves, shown=True),
                           message="curves view " + ("off" if ts.sheet.curves else "on"))
        case dk.ToggleDerivatives():
            return replace(sheet_with(ts, derivatives=not ts.sheet.derivatives),
                           message="velocity and acceleration " +
                                   ("hidden" if ts.sheet.derivatives else "shown"))
        case dk.ToggleGroup(joint):
            return toggle_group(ts, joint)
        case dk.FocusSheet(focused):
            return sheet_with(ts, focused=focused)
        case dk.SheetPress():
            return press(ts, command)
        case dk.SheetMotion():
            return motion(ts, command)
        case dk.SheetRelease():
            return release(ts)
        case dk.SheetWheel():
            return wheel(ts, command)
        case dk.FrameAll():
            return sheet_with(ts, view=TimeView())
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
        case dk.CycleTangent():
            return cycle_tangent(ts)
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

