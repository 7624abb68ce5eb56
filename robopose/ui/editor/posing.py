"""Posing logic of the editor: joint values, drags, targets and the solver; no pygame.

Every function takes an :class:`EditorState` and returns a new one. Functions named ``*_live``
change the document without an undo step (a drag commits one step when it ends).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from robopose.model import JointKind
from robopose.solver import IKResult, step
from robopose.ui.document import Document, Target
from robopose.ui.draw.camera import point3
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.editor.picking import (
    arrow_at,
    direction_on_sphere,
    joint_at,
    link_joint_at,
    nearest_effector,
    target_at,
)
from robopose.ui.editor.solving import solve_targets
from robopose.ui.state import Drag, DragKind, EditorState, SolverStatus, angle_wrap

SMALL_STEP = {JointKind.REVOLUTE: math.radians(1.0), JointKind.PRISMATIC: 0.001}  # [rad], [m]
LARGE_STEP = {JointKind.REVOLUTE: math.radians(10.0), JointKind.PRISMATIC: 0.005}
DRAG_RAD_PER_PX = 0.01  # [rad/px] for a joint whose axis lies in the view plane
ORBIT_RAD_PER_PX = 0.01
KNOB_DEAD_ZONE = 12.0  # [px] around a joint's centre where dragging does not turn it


def commit(state: EditorState, doc: Document, message: str | None = None) -> EditorState:
    """``doc`` as the new document with an undo step, unless nothing changed."""
    if doc == state.doc:
        return state if message is None else replace(state, message=message)
    return replace(state, doc=doc, history=state.history.push(state.doc),
                   message=state.message if message is None else message)


def set_joint_live(state: EditorState, name: str, value: float) -> EditorState:
    """Joint ``name`` at ``value`` [rad or m], clipped into its limits, without an undo step."""
    tree = state.tree
    joint = tree.joint(name)
    if not joint.movable:
        return replace(state, message=f"{name} is fixed")
    value = min(max(float(value), joint.lower), joint.upper)
    pose = state.doc.pose.replace({name: value})
    return replace(state, doc=replace(state.doc, pose=pose))


def set_joint(state: EditorState, name: str, value: float) -> EditorState:
    moved = set_joint_live(state, name, value)
    return commit(state, moved.doc, moved.message if moved.message != state.message else None)


def nudge(state: EditorState, steps: int, large: bool) -> EditorState:
    """Move the selected joint by ``steps`` small (1°, 1 mm) or large (10°, 5 mm) steps."""
    if state.selected is None:
        return replace(state, message="select a joint first (click it, or Tab)")
    joint = state.tree.joint(state.selected)
    if not joint.movable:
        return replace(state, message=f"{joint.name} is fixed")
    size = (LARGE_STEP if large else SMALL_STEP)[joint.kind]
    return set_joint(state, joint.name, state.doc.pose[joint.name] + steps * size)


def select_joint(state: EditorState, offset: int) -> EditorState:
    """Select the movable joint ``offset`` places after the selected one (wrapping)."""
    names = [j.name for j in state.tree.joints if j.movable]
    if not names:
        return state
    if state.selected not in names:
        return replace(state, selected=names[0] if offset > 0 else names[-1])
    k = names.index(state.selected)
    return replace(state, selected=names[(k + offset) % len(names)])


# -- the solver ------------------------------------------------------------------------------


def measured(state: EditorState, solved: bool) -> SolverStatus:
    """The solver status for the pose on screen as it is: each target's distance [m] from its
    effector, after the pose or the targets changed. Unless the change was a solve (``solved``:
    its verdict stands), the last solve's verdict no longer holds: a joint drag, a mirror, a
    library pose, undo, a structure edit, the timeline."""
    doc, tree = state.doc, state.tree
    if not doc.targets:
        return SolverStatus()
    effectors = arm_geometry(tree, doc.pose).effectors
    errors = tuple(sorted((t.effector, float(np.linalg.norm(
        effectors[tree.effector_index(t.effector)] - np.asarray(t.position))))
        for t in doc.targets))
    if solved or errors == state.solver.errors:
        return replace(state.solver, errors=errors)
    return SolverStatus(errors, converged=False, note="posed")


def _status(result: IKResult, note: str, blocked: tuple[str, ...] = ()) -> SolverStatus:
    return SolverStatus(tuple(sorted(result.errors.items())), bool(result.converged),
                        int(result.iterations), note, blocked)


def solve_live(state: EditorState) -> EditorState:
    """A quick warm-started solve (no restarts) after a target moved, without an undo step."""
    doc = state.doc
    if not doc.targets:
        return replace(state, solver=SolverStatus())
    result, blocked = solve_targets(state, live=True)
    return replace(state, doc=replace(doc, pose=result.pose),
                   solver=_status(result, "following", blocked))


def solve_step(state: EditorState) -> EditorState:
    """One CCD sweep toward the targets, as an undo step (collisions are not avoided: a single
    sweep is a look at where CCD goes)."""
    doc = state.doc
    if not doc.targets:
        return replace(state, message="no targets: double-click to place one")
    result = step(state.tree, doc.pose, doc.target_points, weights=doc.target_weights)
    out = commit(state, replace(doc, pose=result.pose), "one CCD sweep")
    return replace(out, solver=_status(result, "one sweep"))


def solve_full(state: EditorState) -> EditorState:
    """Solve to a fixed point (with restarts when stuck), as an undo step."""
    doc = state.doc
    if not doc.targets:
        return replace(state, message="no targets: double-click to place one")
    result, blocked = solve_targets(state, live=False)
    note = "solved" if result.converged else "closest pose found"
    out = commit(state, replace(doc, pose=result.pose), note)
    return replace(out, solver=_status(result, note, blocked))


def toggle_avoidance(state: EditorState) -> EditorState:
    """Turn solving clear of collisions on or off (the pose stays; the next solve follows)."""
    if state.doc.arm.collision is None:
        return replace(state, message="this arm has no collision geometry (no collision: "
                                      "section in its config)")
    on = not state.avoid
    text = "targets are solved clear of collisions" if on else "collisions are not avoided"
    return replace(state, avoid=on, message=text)


# -- targets ---------------------------------------------------------------------------------


def add_target(state: EditorState, x: float, y: float) -> EditorState:
    """A target for the effector nearest the cursor, in the view plane through that effector."""
    geo = arm_geometry(state.tree, state.doc.pose)
    name = nearest_effector(state.camera, geo, x, y)
    if name is None:
        return replace(state, message="this arm has no effectors to target")
    through = geo.effectors[state.tree.effector_index(name)]
    point = point3(state.camera.unproject(x, y, through))
    old = state.doc.target(name)
    weight = old.weight if old is not None else 1.0
    placed = replace(state, doc=state.doc.with_target(Target(name, point, weight)))
    solved = solve_live(placed)
    others = " (E: give it to another effector)" if len(state.tree.effector_names) > 1 else ""
    out = commit(state, solved.doc, f"target for {name}{others}")
    return replace(out, solver=solved.solver, selected_target=name)


def cycle_target_effector(state: EditorState, offset: int = 1) -> EditorState:
    """The selected target given to the next (``offset`` 1) or previous (−1) effector that has
    none, where it is; the solver follows, as one undo step."""
    name = state.selected_target
    target = state.doc.target(name) if name else None
    if target is None:
        return replace(state, message="select a target first (click it)")
    names = state.tree.effector_names
    k = names.index(target.effector)
    free = [n for n in (names[(k + offset * j) % len(names)] for j in range(1, len(names)))
            if state.doc.target(n) is None]
    if not free:
        return replace(state, message=f"no other effector is free: {', '.join(names)} "
                                      "have targets" if len(names) > 1 else
                                      "this arm has one effector")
    moved = replace(target, effector=free[0])
    placed = replace(state, doc=state.doc.without_target(target.effector).with_target(moved))
    solved = solve_live(placed)
    out = commit(state, solved.doc, f"the target is now for {free[0]}")
    return replace(out, solver=solved.solver, selected_target=free[0])


def remove_target(state: EditorState, effector: str | None) -> EditorState:
    if effector is None or state.doc.target(effector) is None:
        return replace(state, message="no target there")
    out = commit(state, state.doc.without_target(effector), f"removed the target of {effector}")
    selected = None if state.selected_target == effector else state.selected_target
    errors = tuple((n, e) for n, e in state.solver.errors if n != effector)
    return replace(out, selected_target=selected, solver=replace(state.solver, errors=errors))


def scale_weight(state: EditorState, factor: float) -> EditorState:
    name = state.selected_target
    target = state.doc.target(name) if name else None
    if target is None:
        return replace(state, message="select a target first (click it)")
    weight = min(max(target.weight * factor, 1e-3), 1e3)
    return set_weight(state, weight)


def set_weight(state: EditorState, weight: float) -> EditorState:
    name = state.selected_target
    target = state.doc.target(name) if name else None
    if target is None:
        return replace(state, message="select a target first (click it)")
    if not (math.isfinite(weight) and weight > 0):
        return replace(state, message=f"a weight must be a positive number, got {weight:g}")
    doc = state.doc.with_target(replace(target, weight=float(weight)))
    return solve_live(commit(state, doc, f"{name}: weight {weight:g}"))


# -- mouse drags -----------------------------------------------------------------------------


def press(state: EditorState, x: float, y: float, pan: bool) -> EditorState:
    """Start a drag: a target's arrow tip (which turns its direction on a sphere around it), a
    target, a joint, or a link (which turns the joint it hangs from) under the cursor; else
    orbit (or pan with ``pan``)."""
    doc = state.doc
    if pan:
        return replace(state, drag=Drag(DragKind.PAN, (x, y), (x, y), doc))
    name = arrow_at(state.camera, doc, x, y) or target_at(state.camera, doc, x, y)
    if name is not None:  # a drag that starts on an arrow's tip turns the direction
        return replace(state, selected_target=name, drag=Drag(DragKind.TARGET, (x, y), (x, y), doc,
                                                              name))
    geo = arm_geometry(state.tree, doc.pose)
    joint = joint_at(state.camera, geo, x, y) or link_joint_at(state.camera, geo, x, y)
    if joint is not None:
        drag = Drag(DragKind.JOINT, (x, y), (x, y), doc, joint, doc.pose[joint])
        leader = state.tree.leader_of(joint)
        message = state.message if leader is None else f"{joint} follows {leader}: moving {leader}"
        return replace(state, selected=joint, drag=drag, message=message)
    return replace(state, drag=Drag(DragKind.ORBIT, (x, y), (x, y), doc))


def _drag_joint(state: EditorState, drag: Drag, x: float, y: float) -> EditorState:
    tree, camera = state.tree, state.camera
    if drag.name is None:  # a joint drag always names its joint
        return state
    i = tree.index(drag.name)
    joint = tree.joints[i]
    # Where the joint was when the drag began: a joint's own centre and axis do not move as it
    # turns, but a follower's do when its leader is upstream of it, which would feed back.
    geo = arm_geometry(tree, drag.before.pose)
    centre = camera.project(geo.positions[i])[0]
    dx, dy = x - drag.last[0], y - drag.last[1]
    value, anchor = drag.value, drag.anchor
    if joint.kind is JointKind.REVOLUTE:
        facing = float(geo.axes[i] @ camera.back)
        if abs(facing) > 0.25:  # turn it like a knob around its centre on the screen
            if math.hypot(x - centre[0], y - centre[1]) < KNOB_DEAD_ZONE:
                return replace(state, drag=replace(drag, last=(x, y)))
            angle = math.atan2(-(y - centre[1]), x - centre[0])  # screen y points down
            if anchor is not None:
                value += math.copysign(1.0, facing) * angle_wrap(angle - anchor)
            anchor = angle
        else:  # the axis lies in the view plane: sideways motion turns it
            value += dx * DRAG_RAD_PER_PX
    else:
        ends = camera.project(np.array([geo.mounts[i], geo.mounts[i] + geo.axes[i]]))
        along = ends[1] - ends[0]  # pixels per metre of travel
        norm2 = float(along @ along)
        if norm2 > 1.0:
            value += float(np.array([dx, dy]) @ along) / norm2
        else:
            value += dx / camera.scale
    moved = set_joint_live(state, joint.name, value)
    return replace(moved, drag=replace(drag, last=(x, y), value=value, anchor=anchor))


def motion(state: EditorState, x: float, y: float) -> EditorState:
    """The cursor moved: continue the drag, or update what is hovered."""
    drag = state.drag
    if drag is None:
        if not state.layout.in_viewport(x, y):
            return replace(state, hovered=None) if state.hovered else state
        geo = arm_geometry(state.tree, state.doc.pose)
        hovered = joint_at(state.camera, geo, x, y)
        return state if hovered == state.hovered else replace(state, hovered=hovered)
    dx, dy = x - drag.last[0], y - drag.last[1]
    if drag.kind is DragKind.ORBIT:
        camera = state.camera.orbit(-dx * ORBIT_RAD_PER_PX, dy * ORBIT_RAD_PER_PX)
        return replace(state, camera=camera, drag=replace(drag, last=(x, y)))
    if drag.kind is DragKind.PAN:
        return replace(state, camera=state.camera.pan(dx, dy), drag=replace(drag, last=(x, y)))
    if drag.kind is DragKind.JOINT:
        return _drag_joint(state, drag, x, y)
    target = state.doc.target(drag.name)
    if target is None:
        return replace(state, drag=None)
    if target.direction is not None and arrow_at(state.camera, drag.before, *drag.start) == drag.name:
        start = drag.before.target(drag.name)
        front = start is None or start.direction is None or \
            float(np.asarray(start.direction) @ state.camera.back) >= 0.0
        direction = direction_on_sphere(state.camera, state.tree, target.position, x, y, front)
        turned = replace(state, doc=state.doc.with_target(replace(target, direction=direction)),
                         drag=replace(drag, last=(x, y)))
        return solve_live(turned)
    point = point3(state.camera.unproject(x, y, target.position))
    moved = replace(state, doc=state.doc.with_target(replace(target, position=point)),
                    drag=replace(drag, last=(x, y)))
    return solve_live(moved)


def release(state: EditorState) -> EditorState:
    """End the drag; a drag that changed the document is one undo step."""
    drag = state.drag
    if drag is None:
        return state
    out = replace(state, drag=None)
    if state.doc != drag.before:
        out = replace(out, history=state.history.push(drag.before))
    return out


def cancel_drag(state: EditorState) -> EditorState:
    """Abandon the drag and put the document back as it was when it started."""
    drag = state.drag
    if drag is None:
        return state
    return replace(state, doc=drag.before, drag=None, message="drag cancelled")
