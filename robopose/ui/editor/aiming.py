"""Where a target asks its effector's axis to point: the presets (Q down, Shift+Q forward,
Alt+Q as it points now); no pygame. Dragging the arrow's tip is a target drag
(:func:`robopose.ui.editor.posing.motion`)."""

from __future__ import annotations

import math
from dataclasses import replace

from robopose.ui.document import AimPreset
from robopose.ui.draw.aim import effector_axis
from robopose.ui.editor.posing import commit, solve_live
from robopose.ui.state import EditorState

DOWN = (0.0, 0.0, -1.0)
FORWARD = (1.0, 0.0, 0.0)


def aim_target(state: EditorState, preset: AimPreset) -> EditorState:
    """The selected target asks for its effector's axis along ``preset``, as one undo step, and
    the solver follows; the same preset again (down or forward) drops the direction."""
    name = state.selected_target
    target = state.doc.target(name) if name else None
    if target is None:
        return replace(state, message="select a target first (click it)")
    if preset is AimPreset.CURRENT:
        _, axis = effector_axis(state.tree, state.doc.pose, target.effector)
        direction: tuple[float, float, float] | None = (float(axis[0]), float(axis[1]), float(axis[2]))
        text = f"{target.effector}: keeps pointing as it does now"
    else:
        direction = DOWN if preset is AimPreset.DOWN else FORWARD
        if target.direction is not None and math.dist(target.direction, direction) < 1e-9:
            direction, text = None, f"{target.effector}: any direction"
        else:
            text = f"{target.effector}: pointing {preset.value} (drag the arrow's tip to turn it)"
    doc = state.doc.with_target(replace(target, direction=direction))
    return solve_live(commit(state, doc, text))
