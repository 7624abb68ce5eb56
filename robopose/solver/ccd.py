"""Cyclic coordinate descent: each joint in turn jumps to its closed-form best in-limit value.

For a revolute joint with world axis ``a`` through ``p``, an effector at ``e`` and its target ``t``
(``r = e − p``, ``s = t − p``) the weighted squared error after turning by ``δ`` is
``const − 2 (C cos δ + S sin δ)`` with ``S = Σ w a·(r × s)`` and ``C = Σ w (r·s − (a·r)(a·s))``
(the components perpendicular to the axis); it is least at ``δ* = atan2(S, C)``. A prismatic joint
sliding by ``d`` along ``a`` has a quadratic error, least at ``d* = Σ w a·(t − e) / Σ w``. Both
are then brought into the joint's limits without ever raising the error, so a sweep never does.

Orientation terms (:mod:`robopose.solver.orientation`) add ``w |R(δ) v − d|²`` for a term's world
vector ``v`` and goal ``d``: the same form with ``r = v`` and ``s = d`` (a direction has no pivot),
so they join the same two sums; a prismatic joint turns no vector and leaves them alone.

Only independent joints are visited; followers (mimic joints) move with their leaders. A leader
whose followers carry targets is updated by :func:`~robopose.solver.coupled.coupled_update`
from fresh frames, and the frames are computed again after it, since its followers may sit
anywhere in the tree.
"""

from __future__ import annotations

import math

from robopose.solver.angle import best_angle
from robopose.solver.coupled import coupled_update
from robopose.solver.kernel import REVOLUTE, Kernel, Vec3
from robopose.solver.problem import Problem
from robopose.solver.rotation import rotation_about

_ORIGIN = (0.0, 0.0, 0.0)


def _update(kernel: Kernel, problem: Problem, q: list[float], j: int, targets, turns, e: list[Vec3], p, a):
    """Move joint ``j`` to its best value.

    ``targets`` are the positions it moves, ``turns`` the orientation term entries it turns.
    Returns ``(True, cos δ, sin δ)`` for a revolute joint turned by ``δ``, ``(False, d, 0)`` for a
    prismatic joint slid by ``d`` [m].
    """
    points, weights = problem.points, problem.weights
    ax, ay, az = a
    if kernel.kind[j] == REVOLUTE:
        px, py, pz = p
        cc = ss = 0.0
        for k in targets:
            w = weights[k]
            ex, ey, ez = e[k]
            tx, ty, tz = points[k]
            rx, ry, rz = ex - px, ey - py, ez - pz
            sx, sy, sz = tx - px, ty - py, tz - pz
            ss += w * (ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx))
            along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
            cc += w * (rx * sx + ry * sy + rz * sz - along)
        for i in turns:  # a term's vector turns with the joint but has no lever arm: r = v, s = d
            w = weights[i]
            rx, ry, rz = e[i]
            sx, sy, sz = points[i]
            ss += w * (ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx))
            along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
            cc += w * (rx * sx + ry * sy + rz * sz - along)
        old = q[j]
        new = best_angle(old, cc, ss, kernel.lower[j], kernel.upper[j])
        q[j] = new
        delta = new - old
        return True, math.cos(delta), math.sin(delta)
    num = den = 0.0
    for k in targets:
        w = weights[k]
        ex, ey, ez = e[k]
        tx, ty, tz = points[k]
        num += w * (ax * (tx - ex) + ay * (ty - ey) + az * (tz - ez))
        den += w
    old = q[j]
    if den <= 0.0:  # the targets it carries ask only for orientations, which a slide keeps
        return False, 0.0, 0.0
    new = min(max(old + num / den, kernel.lower[j]), kernel.upper[j])
    q[j] = new
    return False, new - old, 0.0


def _turn(points: list[Vec3], which, p: Vec3, rot) -> None:
    """Turn ``points[k]`` for ``k`` in ``which`` by the rotation ``rot`` (row-major) about pivot ``p``."""
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = rot
    px, py, pz = p
    for k in which:
        x, y, z = points[k]
        x, y, z = x - px, y - py, z - pz
        points[k] = (px + r0 * x + r1 * y + r2 * z, py + r3 * x + r4 * y + r5 * z,
                     pz + r6 * x + r7 * y + r8 * z)  # fmt: skip


def _slide(points: list[Vec3], which, a: Vec3, d: float) -> None:
    """Move ``points[k]`` for ``k`` in ``which`` by ``d`` [m] along ``a``."""
    dx, dy, dz = a[0] * d, a[1] * d, a[2] * d
    for k in which:
        x, y, z = points[k]
        points[k] = (x + dx, y + dy, z + dz)


def sweep_tip_first(kernel: Kernel, problem: Problem, q: list[float]) -> list[Vec3]:
    """One sweep from the deepest joint to the root, in place on ``q``; returns effector positions.

    A joint's frame depends only on its ancestors, which this order has not moved yet, so one
    forward pass at the start gives every pivot and axis the sweep needs.
    """
    rots, pos, axes = kernel.frames(q)
    e = problem.positions(kernel, rots, pos)
    active, reaches, turns, coupled = problem.active, problem.reaches, problem.turns, problem.coupled
    fresh = True
    for n in range(len(active) - 1, -1, -1):
        j = active[n]
        if coupled[n]:
            rots, pos, axes, e = _coupled(kernel, problem, q, n, (rots, pos, axes) if fresh else None)
            fresh = True
            continue
        targets, turned = reaches[n], turns[n]
        p, a = pos[j], axes[j]
        revolute, c, s = _update(kernel, problem, q, j, targets, turned, e, p, a)
        if not revolute:
            _slide(e, targets, a, c)
            fresh = False
        elif c != 1.0 or s != 0.0:
            rot = rotation_about(a, c, s)
            _turn(e, targets, p, rot)
            if turned:
                _turn(e, turned, _ORIGIN, rot)
            fresh = False
    kernel.complete(q)
    return e


def _coupled(kernel: Kernel, problem: Problem, q: list[float], n: int, frames):
    """:func:`coupled_update` of the ``n``-th active joint; returns the frames and positions after it."""
    coupled_update(kernel, problem, q, n, frames or kernel.frames(kernel.complete(q)))
    rots, pos, axes = kernel.frames(q)
    return rots, pos, axes, problem.positions(kernel, rots, pos)


def sweep_root_first(kernel: Kernel, problem: Problem, q: list[float]) -> list[Vec3]:
    """One sweep from the root to the tips, in place on ``q``; returns effector positions.

    Moving a joint moves the frames below it, so the pivots and axes of the active joints
    further down are carried along with the effectors.
    """
    rots, pos, axes = kernel.frames(q)
    e = problem.positions(kernel, rots, pos)
    active, reaches, turns, coupled = problem.active, problem.reaches, problem.turns, problem.coupled
    below_of = problem.below
    fresh = True
    for n, j in enumerate(active):
        if coupled[n]:
            rots, pos, axes, e = _coupled(kernel, problem, q, n, (rots, pos, axes) if fresh else None)
            fresh = True
            continue
        targets, turned = reaches[n], turns[n]
        p, a = pos[j], axes[j]
        revolute, c, s = _update(kernel, problem, q, j, targets, turned, e, p, a)
        below = below_of[n]
        if not revolute:
            fresh = False
            _slide(e, targets, a, c)
            if below:
                _slide(pos, below, a, c)
            continue
        if c == 1.0 and s == 0.0:
            continue
        fresh = False
        rot = rotation_about(a, c, s)  # one matrix carries the effectors, terms, pivots and axes below
        _turn(e, targets, p, rot)
        if turned:
            _turn(e, turned, _ORIGIN, rot)
        if below:
            _turn(pos, below, p, rot)
            _turn(axes, below, _ORIGIN, rot)
    kernel.complete(q)
    return e
