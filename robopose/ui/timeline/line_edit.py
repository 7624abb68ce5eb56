"""Straight-line segments made and unmade in the editor: the segment after a key frame cycles
from joint by joint to a straight line of each effector in turn, and back (Shift+T); a line's
turn, what of the effector's orientation it holds, cycles from what the effector's frame says
through free, direction, pitch and frame (Alt+T)."""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import ModelError
from robopose.model import JointTree
from robopose.motion import Interpolation, LinePath, StraightPaths
from robopose.motion.turns import Turn, base_axis
from robopose.ui.timeline.state import TimelineState, edited

#: The turns Alt+T cycles through; None: as the effector's frame says.
TURNS: tuple[Turn | None, ...] = (None, Turn.FREE, Turn.DIRECTION, Turn.PITCH, Turn.FRAME)
#: What each turn holds, for the status line.
HOLDS = {Turn.FREE: "the point only", Turn.DIRECTION: "the effector's axis, slerped",
         Turn.PITCH: "the axis's tilt in the arm's plane as the base turns",
         Turn.FRAME: "the effector's whole frame, slerped"}


def cycle_line(state: TimelineState, index: int | None) -> TimelineState:
    """``state`` with the segment after key ``index`` (None: the selected key) made the next
    effector's straight line, or joint by joint after the last effector; one undo step."""
    index = state.selected if index is None else index
    timeline = state.timeline
    if index is None or not 0 <= index < len(timeline):
        return replace(state, message="select a key frame first (, and . step through them)")
    if index == len(timeline) - 1:
        return replace(state, message="the last key frame has no segment after it")
    if timeline[index].interpolation is Interpolation.STEP:
        return replace(state, message=f"the segment after key {index} is a step (it jumps): "
                                      "T gives it an interpolation first")
    effectors = timeline.tree.effector_names
    if not effectors:
        return replace(state, message="the arm has no effector to run on a straight line")
    paths = dict(state.animation.paths)
    current = paths.pop(index, None)
    after = 0 if current is None else effectors.index(current.effector) + 1
    if after < len(effectors):
        paths[index] = LinePath(effectors[after])
        message = f"segment after key {index}: a straight line of {effectors[after]}"
    else:
        message = f"segment after key {index}: joint by joint"
    return _with_paths(state, paths, message)


def cycle_turn(state: TimelineState, index: int | None) -> TimelineState:
    """``state`` with the straight line after key ``index`` (None: the selected key) holding the
    next turn of :data:`TURNS` (a pitch only on an arm whose base joint turns); one undo step."""
    index = state.selected if index is None else index
    if index is None or not 0 <= index < len(state.timeline):
        return replace(state, message="select a key frame first (, and . step through them)")
    paths = dict(state.animation.paths)
    path = paths.get(index)
    if path is None:
        return replace(state, message=f"the segment after key {index} is not a straight line: "
                                      "Shift+T makes it one")
    tree = state.timeline.tree
    choices = [t for t in TURNS if t is not Turn.PITCH or _pitch_applies(tree, path.effector)]
    turn = choices[(choices.index(path.turn) + 1) % len(choices)]
    paths[index] = LinePath(path.effector, turn)
    held = paths[index].turn_on(tree)
    said = (f"as {path.effector}'s frame says: {held.value}" if turn is None else held.value)
    message = f"segment after key {index}: line of {path.effector}, turn {said} ({HOLDS[held]})"
    return _with_paths(state, paths, message)


def _pitch_applies(tree: JointTree, effector: str) -> bool:
    try:
        base_axis(tree, effector)
    except ModelError:
        return False
    return True


def _with_paths(state: TimelineState, paths: dict[int, LinePath], message: str) -> TimelineState:
    """``state`` with its animation's straight lines ``paths`` (one undo step), or the reason
    they cannot be, in the status line."""
    try:
        animation = replace(state.animation, paths=StraightPaths.of(paths))
    except ModelError as exc:
        return replace(state, message=str(exc))
    return edited(state, animation, message)
