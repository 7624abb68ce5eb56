"""Edits of an arm's structure for the editor: add, remove, rename and change joints, effectors.

Pure functions from an :class:`~robopose.model.Arm` to a new one. Named poses survive every
edit: a new joint takes its zero-pose value, a removed one is dropped, a renamed one keeps its
value. Servos and mirror pairs of removed joints are dropped; renames carry over to them.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace

from robopose.errors import ModelError, UnknownNameError
from robopose.model import Arm, Effector, Joint, JointKind, JointTree, MirrorPair, Pose
from robopose.ui.draw.camera import point3

DEFAULT_PRISMATIC_TRAVEL = (-0.05, 0.05)  # [m] limits given to a joint turned prismatic


def remap_pose(pose: Pose, tree: JointTree, renames: Mapping[str, str] | None = None) -> Pose:
    """``pose`` carried over to ``tree``: values by (renamed) joint name, new joints at zero."""
    renames = renames or {}
    values = {renames.get(n, n): v for n, v in pose.items()}
    return tree.pose({n: v for n, v in values.items() if n in tree}).clip(tree)


def rebuild(arm: Arm, tree: JointTree, renames: Mapping[str, str] | None = None) -> Arm:
    """``arm`` with ``tree`` as its structure; servos, mirror pairs and poses follow along."""
    renames = renames or {}
    servos = tuple(
        replace(s, joint=renames.get(s.joint, s.joint))
        for s in arm.servos
        if renames.get(s.joint, s.joint) in tree
    )
    mirror = tuple(
        MirrorPair(renames.get(m.left, m.left), renames.get(m.right, m.right), m.sign)
        for m in arm.mirror
        if renames.get(m.left, m.left) in tree and renames.get(m.right, m.right) in tree
    )
    poses = tuple((name, remap_pose(p, tree, renames)) for name, p in arm.poses)
    collision = arm.collision and arm.collision.remapped(arm.tree, tree, renames)
    return replace(arm, tree=tree, servos=servos, mirror=mirror, poses=poses, collision=collision)


def unique_name(base: str, taken: Iterable[str]) -> str:
    """``base``, or ``base_2``, ``base_3``... whichever is not in ``taken``."""
    if base not in taken:
        return base
    k = 2
    while f"{base}_{k}" in taken:
        k += 1
    return f"{base}_{k}"


def add_child(arm: Arm, parent: str, name: str | None = None) -> tuple[Arm, str]:
    """A new revolute joint under ``parent`` (same axis, offset along the parent's x) and its name.

    The offset is a fifth of the arm's reach (at least 5 cm), so the new joint is visible.
    """
    tree = arm.tree
    base = tree.joint(parent)
    name = name or unique_name(f"{parent}_child", tree.names)
    if name in tree:
        raise ModelError(f"a joint named {name!r} already exists", name)
    offset = max(0.2 * tree.reach, 0.05)
    axis = base.axis if base.kind is not JointKind.FIXED else (0.0, 0.0, 1.0)
    joint = Joint(name, parent, JointKind.REVOLUTE, axis, (offset, 0.0, 0.0),
                  lower=-math.pi / 2, upper=math.pi / 2)
    return rebuild(arm, JointTree((*tree.joints, joint), tree.effectors)), name


def remove_joint(arm: Arm, name: str) -> tuple[Arm, tuple[str, ...]]:
    """``arm`` without joint ``name`` and its subtree, and the followers (mimic joints) of
    anything removed with theirs; also returns the names removed."""
    tree = arm.tree
    gone = set(tree.subtree(name))
    while more := {n for j in tree.joints if j.mimic is not None and j.mimic.joint in gone
                   for n in tree.subtree(j.name)} - gone:
        gone |= more
    joints = [j for j in tree.joints if j.name not in gone]
    if not joints:
        raise ModelError("cannot remove the last joints of an arm", name)
    effectors = [e for e in tree.effectors if e.joint not in gone]
    removed = tuple(n for n in tree.names if n in gone)
    return rebuild(arm, JointTree(joints, effectors)), removed


def rename_joint(arm: Arm, old: str, new: str) -> Arm:
    new = new.strip()
    if not new:
        raise ModelError("a joint name cannot be empty")
    if new != old and new in arm.tree:
        raise ModelError(f"a joint named {new!r} already exists", new)
    return rebuild(arm, arm.tree.replace_joint(old, name=new), {old: new})


def set_kind(arm: Arm, name: str, kind: JointKind) -> Arm:
    """Joint ``name`` turned into ``kind``, with limits that suit it.

    A joint made fixed loses its servo and its mirror pairs.
    """
    joint = arm.tree.joint(name)
    if kind is joint.kind:
        return arm
    if kind is JointKind.PRISMATIC:
        lower, upper = DEFAULT_PRISMATIC_TRAVEL
    elif kind is JointKind.REVOLUTE:
        lower, upper = -math.pi, math.pi
    else:
        lower = upper = 0.0
    out = rebuild(arm, arm.tree.replace_joint(name, kind=kind, lower=lower, upper=upper))
    if kind is JointKind.FIXED:  # a fixed joint has nothing to drive or mirror
        out = replace(
            out,
            servos=tuple(s for s in out.servos if s.joint != name),
            mirror=tuple(m for m in out.mirror if name not in (m.left, m.right)),
        )
    return out


def set_axis(arm: Arm, name: str, axis: Sequence[float]) -> Arm:
    return rebuild(arm, arm.tree.replace_joint(name, axis=tuple(float(v) for v in axis)))


def set_origin(arm: Arm, name: str, xyz: Sequence[float]) -> Arm:
    return rebuild(arm, arm.tree.replace_joint(name, origin_xyz=tuple(float(v) for v in xyz)))


def set_limits(arm: Arm, name: str, lower: float, upper: float) -> Arm:
    return rebuild(arm, arm.tree.replace_joint(name, lower=float(lower), upper=float(upper)))


def place_effector(arm: Arm, name: str, joint: str, point: Sequence[float]) -> Arm:
    """Effector ``name`` on ``joint`` at ``point`` [m] in its frame: added, or moved if it exists."""
    tree = arm.tree
    if joint not in tree:
        raise UnknownNameError("joint", joint, tree.names)
    effector = Effector(name, joint, point3(point))
    effectors = [e for e in tree.effectors if e.name != name]
    index = next((k for k, e in enumerate(tree.effectors) if e.name == name), len(effectors))
    effectors.insert(index, effector)
    return rebuild(arm, JointTree(tree.joints, effectors))
