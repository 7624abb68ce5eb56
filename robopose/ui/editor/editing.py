"""Typed entries, the pose library and structure edits of the editor; no pygame."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace

from robopose.errors import RoboposeError
from robopose.model import Arm, JointKind, Pose
from robopose.ui.editor import library, posing, structure
from robopose.ui.state import EditorState, Entry, EntryPurpose, Question, SolverStatus

KIND_CYCLE = {
    JointKind.REVOLUTE: JointKind.PRISMATIC,
    JointKind.PRISMATIC: JointKind.FIXED,
    JointKind.FIXED: JointKind.REVOLUTE,
}
_NEEDS_JOINT = {EntryPurpose.JOINT_VALUE, EntryPurpose.JOINT_RENAME, EntryPurpose.JOINT_AXIS,
                EntryPurpose.JOINT_ORIGIN, EntryPurpose.JOINT_LIMITS, EntryPurpose.EFFECTOR}


def display_value(kind: JointKind, value: float) -> float:
    """A joint value as the editor shows and reads it: degrees for revolute, mm for prismatic."""
    return math.degrees(value) if kind is JointKind.REVOLUTE else value * 1000.0


def internal_value(kind: JointKind, shown: float) -> float:
    """Inverse of :func:`display_value`: [rad] or [m]."""
    return math.radians(shown) if kind is JointKind.REVOLUTE else shown / 1000.0


def _numbers(text: str, count: int) -> list[float]:
    parts = text.replace(",", " ").split()
    if len(parts) != count:
        raise RoboposeError(f"expected {count} number{'s' if count > 1 else ''}, got {text!r}")
    try:
        return [float(p) for p in parts]
    except ValueError:
        raise RoboposeError(f"expected numbers, got {text!r}") from None


def _prefill(state: EditorState, purpose: EntryPurpose) -> str:
    if purpose in _NEEDS_JOINT and state.selected is not None:
        joint = state.tree.joint(state.selected)
        if purpose is EntryPurpose.JOINT_VALUE:
            return f"{display_value(joint.kind, state.doc.pose[joint.name]):.4g}"
        if purpose is EntryPurpose.JOINT_RENAME:
            return joint.name
        if purpose is EntryPurpose.JOINT_AXIS:
            return " ".join(f"{v:g}" for v in joint.axis)
        if purpose is EntryPurpose.JOINT_ORIGIN:
            return " ".join(f"{v:g}" for v in joint.origin_xyz)
        if purpose is EntryPurpose.JOINT_LIMITS:
            return " ".join(f"{display_value(joint.kind, v):.4g}" for v in (joint.lower, joint.upper))
    if purpose is EntryPurpose.POSE_RENAME and _config_pose(state) is not None:
        return state.library[state.library_index][0]
    if purpose is EntryPurpose.TARGET_WEIGHT and state.selected_target:
        target = state.doc.target(state.selected_target)
        return f"{target.weight:g}" if target else ""
    return ""


def begin_entry(state: EditorState, purpose: EntryPurpose) -> EditorState:
    if purpose in _NEEDS_JOINT and state.selected is None:
        return replace(state, message="select a joint first (click it, or Tab)")
    if purpose is EntryPurpose.POSE_RENAME and _config_pose(state) is None:
        return replace(state, message=_not_in_config(state))
    if purpose is EntryPurpose.TARGET_WEIGHT and state.selected_target is None:
        return replace(state, message="select a target first (click it)")
    return replace(state, entry=Entry(purpose, _prefill(state, purpose)))


def entry_input(state: EditorState, text: str) -> EditorState:
    if state.entry is None:
        return state
    return replace(state, entry=replace(state.entry, text=state.entry.text + text))


def entry_backspace(state: EditorState) -> EditorState:
    if state.entry is None:
        return state
    return replace(state, entry=replace(state.entry, text=state.entry.text[:-1]))


def entry_commit(state: EditorState) -> EditorState:
    """Apply the typed text; a mistake closes the entry with a message saying what was wrong."""
    entry = state.entry
    if entry is None:
        return state
    state = replace(state, entry=None)
    try:
        return _commit(state, entry.purpose, entry.text.strip())
    except RoboposeError as exc:
        return replace(state, message=str(exc))


def _commit(state: EditorState, purpose: EntryPurpose, text: str) -> EditorState:
    if purpose is EntryPurpose.TARGET_WEIGHT:
        return posing.set_weight(state, _numbers(text, 1)[0])
    if purpose is EntryPurpose.POSE_NAME:
        return save_pose(state, text)
    if purpose is EntryPurpose.POSE_RENAME:
        return rename_pose(state, text)
    name = state.selected  # the rest are about the selected joint
    if name is None:
        raise RoboposeError("select a joint first (click it, or Tab)")
    if purpose is EntryPurpose.JOINT_VALUE:
        kind = state.tree.joint(name).kind
        return posing.set_joint(state, name, internal_value(kind, _numbers(text, 1)[0]))
    if purpose is EntryPurpose.JOINT_RENAME:
        arm = structure.rename_joint(state.doc.arm, name, text)
        out = restructure(state, arm, f"renamed {name} to {text}", {name: text})
        return replace(out, selected=text)
    if purpose is EntryPurpose.JOINT_AXIS:
        return restructure(state, structure.set_axis(state.doc.arm, name, _numbers(text, 3)),
                           f"{name}: new axis")
    if purpose is EntryPurpose.JOINT_ORIGIN:
        return restructure(state, structure.set_origin(state.doc.arm, name, _numbers(text, 3)),
                           f"{name}: new origin")
    if purpose is EntryPurpose.JOINT_LIMITS:
        kind = state.tree.joint(name).kind
        lo, hi = (internal_value(kind, v) for v in _numbers(text, 2))
        return restructure(state, structure.set_limits(state.doc.arm, name, lo, hi),
                           f"{name}: new limits")
    if purpose is EntryPurpose.EFFECTOR:
        parts = text.split()
        if len(parts) != 4:
            raise RoboposeError(f"expected a name and 3 numbers, got {text!r}")
        point = _numbers(" ".join(parts[1:]), 3)
        arm = structure.place_effector(state.doc.arm, parts[0], name, point)
        return restructure(state, arm, f"effector {parts[0]} on {name}")
    raise RoboposeError(f"nothing to do with {purpose}")


# -- pose library ----------------------------------------------------------------------------


def _with_library(state: EditorState, poses: Sequence[tuple[str, Pose]], message: str,
                  index: int | None = None) -> EditorState:
    arm = replace(state.doc.arm, poses=tuple(poses))
    out = posing.commit(state, replace(state.doc, arm=arm), message)
    if index is None:
        index = min(state.library_index, max(len(poses) - 1, 0))
    return replace(out, library_index=index)


def save_pose(state: EditorState, name: str) -> EditorState:
    if not name or any(c.isspace() for c in name):
        raise RoboposeError(f"a pose name is one word, got {name!r}")
    poses = [(n, p) for n, p in state.library if n != name]
    index = next((k for k, (n, _) in enumerate(state.library) if n == name), len(poses))
    poses.insert(index, (name, state.doc.pose))
    return _with_library(state, poses, f"saved pose {name}", index)


def rename_pose(state: EditorState, new: str) -> EditorState:
    old = state.library[state.library_index][0]
    if not new or any(c.isspace() for c in new):
        raise RoboposeError(f"a pose name is one word, got {new!r}")
    if new != old and any(n == new for n, _ in state.library):
        raise RoboposeError(f"a pose named {new!r} already exists")
    poses = [(new if n == old else n, p) for n, p in state.library]
    return _with_library(state, poses, f"renamed pose {old} to {new}")


def _config_pose(state: EditorState) -> str | None:
    """The name of the selected library pose when it lives in the arm config."""
    entry = library.selected(state)
    return entry.name if entry is not None and entry.home is library.Home.CONFIG else None


def _not_in_config(state: EditorState) -> str:
    entry = library.selected(state)
    if entry is None:
        return "the pose library is empty"
    return f"pose {entry.name} lives in the animation: rename or delete it in the animation file"


def library_select(state: EditorState, offset: int) -> EditorState:
    found = library.entries(state)
    if not found:
        return replace(state, message="the pose library is empty (P saves the current pose)")
    index = (state.library_index + offset) % len(found)
    entry = found[index]
    return replace(state, library_index=index, message=f"pose {entry.name} ({entry.home.value})")


def library_apply(state: EditorState) -> EditorState:
    entry = library.selected(state)
    if entry is None:
        return replace(state, message="the pose library is empty (P saves the current pose)")
    pose = entry.over(state.doc.pose).clip(state.tree)
    return posing.commit(state, replace(state.doc, pose=pose), f"applied {entry.name}")


def library_delete(state: EditorState) -> EditorState:
    if _config_pose(state) is None:
        return replace(state, message=_not_in_config(state))
    return replace(state, question=Question.DELETE_POSE)


def delete_pose(state: EditorState) -> EditorState:
    name = state.library[state.library_index][0]
    poses = [(n, p) for n, p in state.library if n != name]
    return _with_library(state, poses, f"deleted pose {name}")


def mirror_pose(state: EditorState) -> EditorState:
    arm = state.doc.arm
    if not arm.mirror:
        return replace(state, message="this arm has no mirror map in its config")
    return posing.commit(state, replace(state.doc, pose=arm.mirrored(state.doc.pose)), "mirrored")


# -- structure -------------------------------------------------------------------------------


def restructure(state: EditorState, arm: Arm, message: str,
                renames: Mapping[str, str] | None = None) -> EditorState:
    """``arm`` as the new structure; the pose and targets carry over, as one undo step."""
    pose = structure.remap_pose(state.doc.pose, arm.tree, renames)
    targets = tuple(t for t in state.doc.targets if t.effector in arm.tree.effector_names)
    dropped = len(state.doc.targets) - len(targets)
    if dropped:
        message += f"; dropped {dropped} target{'s' if dropped > 1 else ''}"
    out = posing.commit(state, replace(state.doc, arm=arm, pose=pose, targets=targets), message)
    selected = out.selected if out.selected in arm.tree else None
    return replace(out, selected=selected, solver=SolverStatus(note="structure changed"))


def add_child_joint(state: EditorState) -> EditorState:
    if state.selected is None:
        return replace(state, message="select the parent joint first")
    try:
        arm, name = structure.add_child(state.doc.arm, state.selected)
    except RoboposeError as exc:
        return replace(state, message=str(exc))
    return replace(restructure(state, arm, f"added {name} under {state.selected}"), selected=name)


def ask_remove_joint(state: EditorState) -> EditorState:
    if state.selected is None:
        return replace(state, message="select the joint to remove first")
    return replace(state, question=Question.REMOVE_JOINT)


def remove_joint(state: EditorState) -> EditorState:
    if state.selected is None:
        return replace(state, message="select the joint to remove first")
    try:
        arm, removed = structure.remove_joint(state.doc.arm, state.selected)
    except RoboposeError as exc:
        return replace(state, message=str(exc))
    note = f"removed {', '.join(removed)}; poses keep their other joints"
    return restructure(state, arm, note)


def cycle_kind(state: EditorState) -> EditorState:
    if state.selected is None:
        return replace(state, message="select a joint first")
    joint = state.tree.joint(state.selected)
    kind = KIND_CYCLE[joint.kind]
    try:
        arm = structure.set_kind(state.doc.arm, joint.name, kind)
    except RoboposeError as exc:
        return replace(state, message=str(exc))
    note = f"{joint.name} is now {kind.value}"
    if len(arm.servos) < len(state.doc.arm.servos):
        note += "; its servo is dropped"
    return restructure(state, arm, note)
