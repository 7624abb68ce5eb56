"""Straight-line segments made and unmade in the editor: the segment after a key frame cycles
from joint by joint to a straight line of each effector in turn, and back (Shift+T)."""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import ModelError
from robopose.motion import Interpolation, LinePath, StraightPaths
from robopose.ui.timeline.state import TimelineState, edited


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
    try:
        animation = replace(state.animation, paths=StraightPaths.of(paths))
    except ModelError as exc:
        return replace(state, message=str(exc))
    return edited(state, animation, message)
