"""``apply_timeline(state, command) -> state``: every timeline behaviour, no pygame (the
commands are in :mod:`robopose.ui.timeline.commands`).

Key frames are added from a pose the command carries (the editor's current pose, a library
pose, or the interpolated pose under the playhead), retimed by dragging, deleted, given an
interpolation or a hold; the playhead is scrubbed, or run by :class:`Advance` with the time
that passed (logic never reads a clock). Each edit is one undo step; a drag is one step.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

from robopose.errors import ModelError, RoboposeError
from robopose.model import Pose
from robopose.motion import Interpolation, Loop, PartialPose, PoseLibrary, Timeline, retime
from robopose.ui.timeline import dope_edit
from robopose.ui.timeline.commands import (
    AddKey,
    AddLibraryKey,
    Advance,
    ChangeSpeed,
    CycleLine,
    CycleTurn,
    DeleteKey,
    KeyFromInterpolated,
    MoveKey,
    Retime,
    Scrub,
    SelectKey,
    SetHold,
    SetInterpolation,
    StripMotion,
    StripPress,
    StripRelease,
    TimelineCommand,
    TimelineRedo,
    TimelineUndo,
    ToggleLoop,
    ToggleOnion,
    TogglePlay,
)
from robopose.ui.timeline.dope_commands import SHEET_COMMANDS, SheetCommand
from robopose.ui.timeline.files import FileCommand, apply_file_command
from robopose.ui.timeline.layout import StripZone, key_at
from robopose.ui.timeline.line_edit import cycle_line, cycle_turn
from robopose.ui.timeline.state import (
    SPEEDS,
    TimelineDrag,
    TimelineDragKind,
    TimelineState,
    clamp_playhead,
    edited,
    snap,
    with_animation,
)
from robopose.ui.timeline.transport import advanced, start_time

if TYPE_CHECKING:  # typing_extensions ships with mypy; nothing needs it at run time
    from typing_extensions import TypeIs

MIN_GAP = 0.01  # [s] a new key at the playhead this close to an existing key replaces its pose
_CYCLE = (Interpolation.SMOOTH, Interpolation.EASE, Interpolation.LINEAR, Interpolation.STEP)


# -- key frames ------------------------------------------------------------------------------


def _index(state: TimelineState, index: int | None) -> int | None:
    index = state.selected if index is None else index
    if index is None or not 0 <= index < len(state.timeline):
        return None
    return index


def _key_near(state: TimelineState, t: float) -> int | None:
    for i, k in enumerate(state.timeline.keys):
        if abs(k.time - t) < MIN_GAP:
            return i
    return None


def _insert(state: TimelineState, pose: PartialPose | str, what: str,
            library: PoseLibrary | None = None) -> TimelineState:
    """A key frame for ``pose`` at the playhead, or a new pose for the key already there."""
    timeline = state.timeline if library is None else state.timeline.with_library(library)
    t = state.playhead
    near = _key_near(state, t)
    try:
        if near is not None:
            timeline = timeline.set_pose(near, pose)
            index, message = near, f"key {near} at {timeline[near].time:.2f} s now holds {what}"
        else:
            timeline = timeline.add_pose(t, pose, state.new_interpolation)
            index = next(i for i, k in enumerate(timeline.keys) if k.time == t)
            message = f"key frame at {t:.2f} s from {what}"
    except ModelError as exc:
        return replace(state, message=f"cannot add a key frame here: {exc}")
    return edited(state, state.animation.with_timeline(timeline), message, selected=index)


def add_key(state: TimelineState, pose: Pose) -> TimelineState:
    return _insert(state, PartialPose.from_pose(state.arm.tree, pose.clip(state.arm.tree)),
                   "the current pose")


def add_library_key(state: TimelineState, name: str, pose: Pose | PartialPose) -> TimelineState:
    library = state.timeline.library
    partial = pose if isinstance(pose, PartialPose) else PartialPose.from_pose(state.arm.tree, pose)
    if name in library and library[name] != partial:
        return _insert(state, partial, f"pose {name!r} (inline: the file's {name!r} differs)")
    if name not in library:
        library = library.with_pose(name, partial)
    return _insert(state, name, f"pose {name!r}", library)


def key_from_interpolated(state: TimelineState) -> TimelineState:
    pose = state.pose_at_playhead()
    if pose is None:
        return replace(state, message="no key frames to interpolate between")
    return _insert(state, PartialPose.from_pose(state.arm.tree, pose), "the interpolated pose")


def delete_key(state: TimelineState, index: int | None) -> TimelineState:
    index = _index(state, index)
    if index is None:
        return replace(state, message="select a key frame first (, and . step through them)")
    t = state.timeline[index].time
    timeline = state.timeline.delete(index)
    selected = min(index, len(timeline) - 1) if len(timeline) else None
    return edited(state, state.animation.with_timeline(timeline), f"deleted the key at {t:.2f} s",
                  selected=selected)


def select_key(state: TimelineState, offset: int) -> TimelineState:
    n = len(state.timeline)
    if not n:
        return replace(state, message="no key frames yet (I adds one at the playhead)")
    if state.selected is None:
        times = [k.time for k in state.timeline.keys]
        after = [i for i, t in enumerate(times) if t > state.playhead + 1e-9]
        index = (after[0] if after else n - 1) if offset > 0 else max(
            [i for i, t in enumerate(times) if t < state.playhead - 1e-9] or [0])
    else:
        index = (state.selected + offset) % n
    return replace(state, selected=index, playhead=state.timeline[index].time,
                   playback=replace(state.playback, playing=False))


def set_interpolation(state: TimelineState, interpolation: Interpolation | None,
                      index: int | None) -> TimelineState:
    if index is None and state.sheet.selection:
        return dope_edit.set_selection_interpolation(state, interpolation)
    index = _index(state, index)
    if index is None:
        new = interpolation or _CYCLE[(_CYCLE.index(state.new_interpolation) + 1) % len(_CYCLE)]
        return replace(state, new_interpolation=new,
                       message=f"new key frames use {new.value} interpolation")
    current = state.timeline[index].interpolation
    new = interpolation or _CYCLE[(_CYCLE.index(current) + 1) % len(_CYCLE)]
    timeline = state.timeline.set_interpolation(index, new)
    return edited(state, state.animation.with_timeline(timeline),
                  f"segment after key {index}: {new.value}")


def set_hold(state: TimelineState, hold: float, index: int | None) -> TimelineState:
    if index is None and state.sheet.selection:
        return dope_edit.set_selection_hold(state, hold)
    index = _index(state, index)
    if index is None:
        return replace(state, message="select a key frame first")
    try:
        timeline = state.timeline.set_hold(index, hold)
    except ModelError as exc:
        return replace(state, message=str(exc))
    return edited(state, state.animation.with_timeline(timeline),
                  f"key {index} holds {float(hold):.2f} s (later keys shift)")


def _moved(state: TimelineState, index: int, time: float) -> tuple[Timeline, int] | None:
    """The timeline with key ``index`` at ``time`` [s] and the key's new index, or None."""
    key = state.timeline[index]
    try:
        timeline = state.timeline.move(index, max(0.0, time))
    except ModelError:
        return None
    moved = replace(key, time=max(0.0, float(time)))
    return timeline, next(i for i, k in enumerate(timeline.keys) if k == moved)


def move_key(state: TimelineState, index: int, time: float) -> TimelineState:
    if _index(state, index) is None:
        return replace(state, message=f"key frame {index} does not exist")
    out = _moved(state, index, time)
    if out is None:
        return replace(state, message=f"cannot move key {index} to {time:.2f} s: it would overlap "
                                      "a neighbour's hold")
    timeline, new_index = out
    return edited(state, state.animation.with_timeline(timeline),
                  f"key moved to {timeline[new_index].time:.2f} s", selected=new_index)


def do_retime(state: TimelineState) -> TimelineState:
    if state.report is None or state.report.ok:
        return replace(state, message="pre-flight: nothing exceeds a cap; no retime needed")
    result = retime(state.arm, state.animation)
    stretched = ", ".join(f"segment {s.segment} ×{s.factor:.2f}" for s in result.stretched)
    left = "" if result.ok else f"; {len(result.report.excesses)} excess(es) a retime cannot fix"
    return edited(state, result.applied_to(state.animation),
                  f"retimed: {stretched or 'nothing to stretch'}{left}")


# -- playback --------------------------------------------------------------------------------


def scrub(state: TimelineState, t: float) -> TimelineState:
    return replace(state, playhead=clamp_playhead(state, t))


def toggle_play(state: TimelineState) -> TimelineState:
    if state.duration <= 0.0:
        return replace(state, message="add two key frames to play a motion")
    playing = not state.playback.playing
    playhead = state.playhead
    if playing:  # from the playhead, or from the in point when outside the play range
        playhead = start_time(state.transport, state.duration, playhead)
    return replace(state, playhead=playhead, playback=replace(state.playback, playing=playing),
                   message="playing" if playing else f"paused at {playhead:.2f} s")


def toggle_loop(state: TimelineState) -> TimelineState:
    loop = Loop.once() if state.repeats else Loop.infinite()
    return edited(state, state.animation.with_loop(loop),
                  "loops forever" if loop.forever else "plays once")


def change_speed(state: TimelineState, steps: int) -> TimelineState:
    speeds = list(SPEEDS)
    current = min(range(len(speeds)), key=lambda i: abs(speeds[i] - state.playback.speed))
    speed = speeds[min(max(current + steps, 0), len(speeds) - 1)]
    return replace(state, playback=replace(state.playback, speed=speed),
                   message=f"playback speed {speed:g}x")


def advance(state: TimelineState, dt: float) -> TimelineState:
    """The playhead moved on by ``dt`` [s] of wall time at the playback speed; at the end of
    the play range it wraps within the loop range when the animation loops, else playback
    stops there."""
    if not state.playback.playing or not math.isfinite(dt) or dt <= 0:
        return state
    t, playing = advanced(state.transport, state.duration, state.repeats, state.playhead,
                          dt * state.playback.speed)
    if playing:
        return replace(state, playhead=t)
    return replace(state, playhead=t, playback=replace(state.playback, playing=False),
                   message="end of the animation" if t >= state.duration - 1e-9
                   else f"end of the play range at {t:.2f} s")


# -- history ---------------------------------------------------------------------------------


def undo(state: TimelineState) -> TimelineState:
    if not state.undo:
        return replace(state, message="nothing to undo in the timeline")
    return with_animation(state, state.undo[-1], undo=state.undo[:-1],
                          redo=(*state.redo, state.animation), drag=None,
                          message="timeline edit undone")


def redo(state: TimelineState) -> TimelineState:
    if not state.redo:
        return replace(state, message="nothing to redo in the timeline")
    return with_animation(state, state.redo[-1], redo=state.redo[:-1],
                          undo=(*state.undo, state.animation), drag=None,
                          message="timeline edit redone")


# -- pointer ---------------------------------------------------------------------------------


def press(state: TimelineState, c: StripPress) -> TimelineState:
    zone = c.layout.zone(c.x, c.y)
    span = state.span()
    t = c.layout.x_to_time(c.x, span)
    if zone in (StripZone.NONE, StripZone.HEADER):
        return state
    times = [k.time for k in state.timeline.keys]
    index = key_at(c.layout, times, span, c.x, c.y)
    if index is not None:
        drag = TimelineDrag(TimelineDragKind.KEY, t, state.animation, span, index, times[index])
        return replace(state, selected=index, drag=drag, playhead=times[index],
                       playback=replace(state.playback, playing=False))
    drag = TimelineDrag(TimelineDragKind.PLAYHEAD, t, state.animation, span)
    return replace(scrub(state, t), drag=drag, selected=None if zone is StripZone.RULER
                   else state.selected)


def motion(state: TimelineState, c: StripMotion) -> TimelineState:
    drag = state.drag
    if drag is None:
        return state
    t = c.layout.x_to_time(c.x, drag.span)
    if drag.kind is TimelineDragKind.PLAYHEAD or drag.index is None:
        return scrub(state, t)
    wanted = drag.key_time + (t - drag.grab)
    wanted = max(0.0, wanted) if c.fine else snap(wanted)
    base = replace(state, animation=drag.before)
    out = _moved(base, drag.index, wanted)
    if out is None:
        return state  # would overlap a hold: the key stays at its last valid place
    timeline, index = out
    # Straight lines are solved again for every new timeline (about 40 ms a line-second): with
    # them the marks wait for the release, as the dope sheet's do; without, they follow the key.
    return with_animation(state, drag.before.with_timeline(timeline), check=not drag.before.paths,
                          selected=index, playhead=timeline[index].time,
                          message=f"key at {wanted:.2f} s")


def release(state: TimelineState) -> TimelineState:
    drag = state.drag
    if drag is None:
        return state
    state = replace(state, drag=None)
    if drag.kind is TimelineDragKind.KEY:
        return edited(state, state.animation, state.message, before=drag.before)
    return state


def _for_the_sheet(command: TimelineCommand | FileCommand) -> TypeIs[SheetCommand]:
    return isinstance(command, SHEET_COMMANDS)


def _apply(state: TimelineState, command: TimelineCommand | FileCommand) -> TimelineState:
    match command:
        case AddKey(pose):
            return add_key(state, pose)
        case AddLibraryKey(name, pose):
            return add_library_key(state, name, pose)
        case KeyFromInterpolated():
            return key_from_interpolated(state)
        case DeleteKey(index):
            return delete_key(state, index)
        case SelectKey(offset):
            return select_key(state, offset)
        case SetInterpolation(interpolation, index):
            return set_interpolation(state, interpolation, index)
        case CycleLine(index):
            return cycle_line(state, index)
        case CycleTurn(index):
            return cycle_turn(state, index)
        case SetHold(hold, index):
            return set_hold(state, hold, index)
        case MoveKey(index, time):
            return move_key(state, index, time)
        case Scrub(time):
            return scrub(state, time)
        case TogglePlay():
            return toggle_play(state)
        case ToggleLoop():
            return toggle_loop(state)
        case ChangeSpeed(steps):
            return change_speed(state, steps)
        case Advance(dt):
            return advance(state, dt)
        case ToggleOnion():
            return replace(state, onion=not state.onion,
                           message="onion skin " + ("off" if state.onion else "on"))
        case Retime():
            return do_retime(state)
        case TimelineUndo():
            return undo(state)
        case TimelineRedo():
            return redo(state)
        case StripPress():
            return press(state, command)
        case StripMotion():
            return motion(state, command)
        case StripRelease():
            return release(state)
        case _:
            if _for_the_sheet(command):
                return dope_edit.apply_sheet(state, command)
            return apply_file_command(state, command)


def apply_timeline(state: TimelineState,
                   command: TimelineCommand | FileCommand) -> TimelineState:
    """The timeline state after ``command``; user mistakes become a message, never a raise."""
    try:
        return _apply(state, command)
    except RoboposeError as exc:
        return replace(state, message=str(exc))
