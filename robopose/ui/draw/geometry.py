"""World-space geometry of an arm at a pose, for drawing and picking; numpy only, no pygame.

:func:`arm_geometry` turns a tree and a pose into what the view draws: joint positions and
world axes, link segments, prismatic rails, limit arcs and effector points [m]. The view projects
them through a :class:`~robopose.ui.draw.camera.Camera`; the editor's picking uses the same numbers.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property, lru_cache

import numpy as np

from robopose.model import JointKind, JointTree, Pose, joint_frames
from robopose.model.kinematics import effector_positions
from robopose.ui.draw.camera import Camera, ViewPreset, camera_along, plane_normal

ANGLE_TOL = 1e-3  # [rad] a revolute joint this close to a limit counts as at it
LENGTH_TOL = 1e-4  # [m] same for prismatic joints


class LimitSide(Enum):
    """Where a joint sits relative to its limits."""

    NONE = 0
    LOWER = 1
    UPPER = 2


@dataclass(frozen=True)
class Link:
    """A straight piece of the arm from ``start`` to ``end`` [m].

    It joins joint index ``source`` (−1: the base) to joint index ``joint`` (for an effector's
    link, both are the effector's joint).
    """

    start: np.ndarray
    end: np.ndarray
    joint: int
    source: int


@dataclass(frozen=True)
class ArmGeometry:
    """Everything about an arm at one pose that the view draws, in world coordinates [m].

    ``positions`` (N, 3): each joint's origin after its motion (a prismatic joint's slider);
    ``mounts`` (N, 3): where each joint sits on its parent (equal to ``positions`` except for
    prismatic joints); ``axes`` (N, 3): unit joint axes in the world; ``zero_dirs`` (N, 3): a
    unit direction perpendicular to a revolute axis that turns with the joint (its needle);
    ``effectors`` (E, 3); ``links``; ``limit_sides`` per joint.
    """

    tree: JointTree
    pose: Pose
    positions: np.ndarray
    mounts: np.ndarray
    axes: np.ndarray
    zero_dirs: np.ndarray
    effectors: np.ndarray
    links: tuple[Link, ...]
    limit_sides: tuple[LimitSide, ...]

    @cached_property
    def binormals(self) -> np.ndarray:
        """``axes × zero_dirs``: with the needle, the plane a revolute joint turns in, (N, 3)."""
        return np.cross(self.axes, self.zero_dirs)

    def points(self) -> np.ndarray:
        """Every characteristic point (base, joints, mounts, effectors), for framing, shape (M, 3)."""
        return np.vstack([np.zeros((1, 3)), self.positions, self.mounts, self.effectors])

    def revolute_arc(self, index: int, radius: float, segments: int = 48) -> np.ndarray:
        """Points [m] of joint ``index``'s allowed range as an arc of ``radius`` about its axis.

        Runs from the lower to the upper limit (a full circle for a continuous joint), shape
        (K, 3); the needle direction ``zero_dirs[index]`` is at the current value.
        """
        return self.arc_points(index, self.arc_angles(index, segments), radius)

    def arc_angles(self, index: int, segments: int = 48) -> np.ndarray:
        """Angles [rad] from the needle of joint ``index``'s limit arc, lower to upper limit."""
        joint = self.tree.joints[index]
        q = float(self.pose.q[index])
        if joint.continuous:
            lo, hi = q - math.pi, q + math.pi
        else:
            lo, hi = joint.lower, joint.upper
        count = max(6, math.ceil(segments * (hi - lo) / (2 * math.pi)) + 1)
        return np.linspace(lo, hi, count) - q

    def arc_points(self, index: int, phi: np.ndarray, radius: float | np.ndarray) -> np.ndarray:
        """Points at angles ``phi`` [rad] from joint ``index``'s needle, ``radius`` [m] from it.

        ``radius`` may be one number or one per angle.
        """
        v, w = self.zero_dirs[index], self.binormals[index]
        phi = np.asarray(phi, dtype=float).reshape(-1, 1)
        r = np.asarray(radius, dtype=float).reshape(-1, 1)
        return self.positions[index] + r * (np.cos(phi) * v + np.sin(phi) * w)

    def prismatic_rail(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """The ends [m] of a prismatic joint's travel, at its lower and upper limit."""
        joint = self.tree.joints[index]
        base, axis = self.mounts[index], self.axes[index]
        return base + joint.lower * axis, base + joint.upper * axis


def _limit_side(kind: JointKind, q: float, lower: float, upper: float) -> LimitSide:
    tol = LENGTH_TOL if kind is JointKind.PRISMATIC else ANGLE_TOL
    if kind is JointKind.FIXED:
        return LimitSide.NONE
    if math.isfinite(lower) and q <= lower + tol:
        return LimitSide.LOWER
    if math.isfinite(upper) and q >= upper - tol:
        return LimitSide.UPPER
    return LimitSide.NONE


def _perpendicular(axis: np.ndarray, candidates: list[np.ndarray]) -> np.ndarray:
    """The first candidate with a usable component perpendicular to ``axis``, normalised."""
    for c in candidates:
        perp = c - axis * float(axis @ c)
        norm = float(np.linalg.norm(perp))
        if norm > 1e-6 * max(1.0, float(np.linalg.norm(c))):
            return perp / norm
    return np.zeros(3)


def arm_geometry(tree: JointTree, pose: Pose, base: np.ndarray | None = None) -> ArmGeometry:
    """The geometry of ``tree`` at ``pose`` (optionally placed by a 4×4 ``base`` transform).

    The last few results at the base are cached: the view, the panel and picking ask for the
    same pose in one frame.
    """
    if base is None:
        return _cached_geometry(tree, pose)
    return _arm_geometry(tree, pose, base)


@lru_cache(maxsize=16)
def _cached_geometry(tree: JointTree, pose: Pose) -> ArmGeometry:
    return _arm_geometry(tree, pose, None)


def _arm_geometry(tree: JointTree, pose: Pose, base: np.ndarray | None) -> ArmGeometry:
    frames = joint_frames(tree, pose, base)
    q = tree.check_pose(pose)
    positions = frames[:, :3, 3].copy()
    rotations = frames[:, :3, :3]
    axes = np.einsum("nij,nj->ni", rotations, tree.axes)
    mounts = positions.copy()
    for i, kind in enumerate(tree.kinds):
        if kind is JointKind.PRISMATIC:
            mounts[i] = positions[i] - axes[i] * q[i]
    effectors = effector_positions(tree, frames)
    base_point = np.zeros(3) if base is None else np.asarray(base, dtype=float)[:3, 3]

    links: list[Link] = []
    for i, parent in enumerate(tree.parent_indices):
        start = base_point if parent < 0 else positions[parent]
        if np.linalg.norm(mounts[i] - start) > 1e-9:
            links.append(Link(start, mounts[i], i, int(parent)))
    for e, j in enumerate(tree.effector_joints):
        if np.linalg.norm(effectors[e] - positions[j]) > 1e-9:
            links.append(Link(positions[j], effectors[e], int(j), int(j)))

    # The needle of a revolute joint follows whatever hangs off it, else its own frame.
    zero_dirs = np.zeros_like(axes)
    for i, kind in enumerate(tree.kinds):
        if kind is not JointKind.REVOLUTE:
            continue
        hanging = [positions[c] - positions[i] for c in tree.children[i]]
        hanging += [
            effectors[e] - positions[i] for e, j in enumerate(tree.effector_joints) if j == i
        ]
        frame_axes = [rotations[i][:, k] for k in range(3)]
        zero_dirs[i] = _perpendicular(axes[i], [*hanging, *frame_axes])

    sides = tuple(
        _limit_side(kind, float(q[i]), float(tree.lower[i]), float(tree.upper[i]))
        for i, kind in enumerate(tree.kinds)
    )
    return ArmGeometry(
        tree, pose, positions, mounts, axes, zero_dirs, effectors, tuple(links), sides
    )


def planar_normal(tree: JointTree) -> np.ndarray | None:
    """The world normal of a planar arm (all movable axes parallel at the zero pose), else None."""
    geometry = arm_geometry(tree, tree.zero_pose())
    movable = [i for i, k in enumerate(tree.kinds) if k is JointKind.REVOLUTE]
    if not movable:
        return None
    return plane_normal(geometry.axes[movable])


def default_camera(
    tree: JointTree, width: int, height: int, preset: ViewPreset | None = None
) -> Camera:
    """The camera an arm opens with: ``preset``, else along a planar arm's normal, else iso."""
    if preset is None:
        normal = planar_normal(tree)
        if normal is not None:
            return camera_along(normal, width=width, height=height)
        preset = ViewPreset.ISO
    return Camera(width=width, height=height).with_view(preset)


def reach_points(tree: JointTree, poses: list[Pose] | None = None) -> np.ndarray:
    """Points that frame an arm: its joints and effectors at ``poses`` (or the zero pose), [m]."""
    poses = poses or [tree.zero_pose()]
    return np.vstack([arm_geometry(tree, p).points() for p in poses])


@dataclass(frozen=True)
class Scene:
    """What one frame shows: an arm at a pose, optional targets, ghosts and highlights.

    ``targets`` maps effector names to world positions [m]; ``unreachable`` names the targets the
    solver could not reach; ``ghosts`` are poses drawn faintly behind the arm; ``selected`` and
    ``hovered`` name joints to emphasise. ``colliding`` names the bodies in collision (link
    names: a joint's name for the body it moves, anything else for the base) and ``contacts``
    marks where [m].
    """

    tree: JointTree
    pose: Pose
    targets: Mapping[str, tuple[float, float, float]] = field(default_factory=dict)
    unreachable: frozenset[str] = frozenset()
    ghosts: tuple[Pose, ...] = ()
    selected: str | None = None
    hovered: str | None = None
    selected_target: str | None = None
    colliding: frozenset[str] = frozenset()
    contacts: tuple[tuple[float, float, float], ...] = ()
