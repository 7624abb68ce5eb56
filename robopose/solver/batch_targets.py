"""The inputs of :func:`~robopose.solver.batch.solve_many`, checked and laid out for the arrays.

Positions are (N, 3) points [m] per effector; a direction is an (N, 3) array of world directions
for the effector's axis (normalised here); an orientation is an (N, 3) array of roll, pitch, yaw
[rad], an (N, 4) array of quaternions ``(x, y, z, w)`` or an (N, 3, 3) array of rotation matrices
— the shapes of a single :class:`~robopose.solver.target.Target`'s parts with a leading N. The
orientation parts become the unit-vector terms of :mod:`robopose.solver.orientation`, each
problem's goal vectors being the columns of its rotation (or its direction).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointTree, Pose
from robopose.model.transforms import matrix_rpy
from robopose.solver.batch_ccd import Layout
from robopose.solver.batch_frames import V3, Arr, needed_joints
from robopose.solver.kernel import Kernel
from robopose.solver.problem import Problem
from robopose.solver.target import Target


def points_of(tree: JointTree, targets: Mapping[str, object]) -> tuple[int, dict[str, Arr]]:
    """The number of problems and each target as a float (N, 3) array, checked."""
    if not targets:
        raise ModelError("solve_many needs at least one target (effector → (N, 3) points [m])")
    out: dict[str, Arr] = {}
    count = None
    first = ""
    for name, value in targets.items():
        tree.effector_index(name)  # UnknownNameError listing the effectors
        try:
            points = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ModelError(f"targets[{name!r}] must be an (N, 3) array of points [m], got {value!r}",
                             name) from None
        if points.ndim != 2 or points.shape[1] != 3:
            raise ModelError(f"targets[{name!r}] must be an (N, 3) array of points [m], got shape "
                             f"{points.shape}", name)
        if count is None:
            count, first = points.shape[0], name
        elif points.shape[0] != count:
            raise ModelError(f"targets[{name!r}] has {points.shape[0]} points, targets[{first!r}] has "
                             f"{count}: every target needs one point per problem", name)
        bad = ~np.isfinite(points).all(axis=1)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise ModelError(f"targets[{name!r}][{row}] must be finite, got {points[row].tolist()}", name)
        out[name] = points
    assert count is not None
    return count, out


def starts_of(tree: JointTree, start: object, count: int) -> Arr:
    """The start poses as a (joints, N) array, clipped into the limits and completed."""
    if isinstance(start, Pose):
        rows = np.broadcast_to(tree.check_pose(start), (count, len(tree)))
    elif isinstance(start, np.ndarray) or (isinstance(start, Sequence) and start
                                           and not isinstance(start[0], Pose)):
        rows = np.asarray(start, dtype=float)
        if rows.shape == (len(tree),):
            rows = np.broadcast_to(rows, (count, len(tree)))
        elif rows.shape != (count, len(tree)):
            raise ModelError(f"start must be one pose ({len(tree)},) or {count} poses ({count}, "
                             f"{len(tree)}) in tree order, got shape {rows.shape}")
    else:
        poses = list(start)  # type: ignore[call-overload]
        if len(poses) != count:
            raise ModelError(f"start has {len(poses)} poses for {count} problems")
        rows = np.array([tree.check_pose(p) for p in poses], dtype=float).reshape(count, len(tree))
    q = np.clip(rows, tree.lower, tree.upper).T.copy()
    return tree.mimic_map.complete(q.T).T.copy() if tree.followers else q


def columns_of(points: Arr) -> V3:
    """An (N, 3) array as three contiguous (N,) arrays."""
    return (np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]),
            np.ascontiguousarray(points[:, 2]))


def pick(goals: list[V3], idx: Arr) -> list[V3]:
    """The goals of the problems ``idx``."""
    return [(x[idx], y[idx], z[idx]) for x, y, z in goals]


def _rows(name: str, what: str, value: object, count: int, shapes: tuple[tuple[int, ...], ...]) -> Arr:
    """``value`` as a float array of one of ``shapes`` (with a leading ``count``), finite."""
    try:
        out = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{what}[{name!r}] must be numbers, got {value!r}", name) from None
    if out.ndim < 1 or out.shape[0] != count or out.shape[1:] not in shapes:
        wanted = " or ".join(str((count, *s)).replace(",)", ")") for s in shapes)
        raise ModelError(f"{what}[{name!r}] must have shape {wanted}, got shape {out.shape}", name)
    bad = ~np.isfinite(out.reshape(count, -1)).all(axis=1)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ModelError(f"{what}[{name!r}][{row}] must be finite, got {out[row].tolist()}", name)
    return out


def rotations(rpy_or_quaternion: Arr) -> Arr:
    """(N, 3, 3) rotations of (N, 3) roll-pitch-yaw [rad] (URDF: Rz(yaw) Ry(pitch) Rx(roll)), of
    (N, 4) quaternions (x, y, z, w), normalised, or of (N, 3, 3) matrices as given.

    Mirrors :func:`robopose.model.transforms.rpy_matrix` and
    :func:`robopose.solver.target.quaternion_matrix` over arrays."""
    a = rpy_or_quaternion
    if a.ndim == 3:
        return a
    if a.shape[1] == 4:
        x, y, z, w = (a / np.linalg.norm(a, axis=1, keepdims=True)).T
        return np.stack([
            1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
            2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
        ], axis=1).reshape(-1, 3, 3)  # fmt: skip
    cr, cp, cy = np.cos(a).T
    sr, sp, sy = np.sin(a).T
    return np.stack([
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    ], axis=1).reshape(-1, 3, 3)  # fmt: skip


def layout_of(tree: JointTree, kernel: Kernel, points: dict[str, Arr], count: int,
              directions: Mapping[str, object] | None, orientations: Mapping[str, object] | None,
              weights: Mapping[str, float] | None, orientation_weights: Mapping[str, float] | None,
              angle_length: float) -> tuple[Layout, list[V3], tuple[str, ...], Callable[[int], dict]]:
    """The layout, each entry's goals (three (N,) arrays), the target names, and a function giving
    problem i's targets as :func:`~robopose.solver.solve` takes them."""
    directions, orientations = directions or {}, orientations or {}
    for what, parts in (("directions", directions), ("orientations", orientations)):
        for name in parts:
            if name not in points:
                raise ModelError(f"{what}[{name!r}]: the effector needs a position target too", name)
    both = set(directions) & set(orientations)
    if both:
        name = sorted(both)[0]
        raise ModelError(f"{name!r} has a direction and an orientation: a target takes one", name)
    for name in (weights or {}):
        if name not in points:
            raise ModelError(f"weights[{name!r}]: no such target", name)
    goals_of: dict[str, Arr] = {}
    one: dict[str, object] = {}
    for name, p in points.items():
        w = (weights or {}).get(name, 1.0)
        ow = (orientation_weights or {}).get(name, 1.0)
        first = tuple(p[0]) if count else (0.0, 0.0, 0.0)  # any point: the layout is the same
        if name in directions:
            d = _rows(name, "directions", directions[name], count, ((3,),))
            norm = np.linalg.norm(d, axis=1)
            if (norm == 0.0).any():
                row = int(np.flatnonzero(norm == 0.0)[0])
                raise ModelError(f"directions[{name!r}][{row}] must not be zero", name)
            goals_of[name] = (d / norm[:, None])[:, None, :]  # one term: the direction
            one[name] = Target(first, direction=(0.0, 0.0, 1.0), weight=w, orientation_weight=ow)
        elif name in orientations:
            r = rotations(_rows(name, "orientations", orientations[name], count, ((3,), (4,), (3, 3))))
            goals_of[name] = np.transpose(r, (0, 2, 1))  # three terms: the goal's columns
            one[name] = Target(first, rpy=(0.0, 0.0, 0.0), weight=w, orientation_weight=ow)
        else:
            one[name] = Target(first, weight=w) if w != 1.0 else first
    problem = Problem(tree, kernel, one, None, angle_length)
    needed = needed_joints(kernel, [j for j, _ in problem.anchors] + [j for j, _ in problem.vectors]
                           + list(problem.active) + [m for group in problem.members for m, _, _ in group])
    goals = [columns_of(points[name]) for name in problem.names]
    for k, entries, _ in problem.frames:
        for c, _i in enumerate(entries):
            goals.append(columns_of(goals_of[problem.names[k]][:, c, :]))

    def single(i: int) -> dict[str, object]:
        out: dict[str, object] = {}
        for name, p in points.items():
            w = (weights or {}).get(name, 1.0)
            ow = (orientation_weights or {}).get(name, 1.0)
            if name in directions:
                out[name] = Target(tuple(p[i]), direction=tuple(goals_of[name][i, 0]), weight=w,
                                   orientation_weight=ow)
            elif name in orientations:
                rpy = matrix_rpy(np.transpose(goals_of[name][i]))
                out[name] = Target(tuple(p[i]), rpy=rpy, weight=w, orientation_weight=ow)
            else:
                out[name] = Target(tuple(p[i]), weight=w) if w != 1.0 else p[i]
        return out

    return Layout(problem, needed), goals, problem.names, single
