"""One CCD sweep over many problems at once: the closed-form joint update of
:mod:`robopose.solver.ccd`, each float an (n,) array (one entry per problem).

For a revolute joint (world axis ``a`` through ``p``, ``r = e − p``, ``s = t − p``) every problem
gets ``δ* = atan2(S, C)`` with ``S = Σ w a·(r × s)`` and ``C = Σ w (r·s − (a·r)(a·s))``, moved
into the limits as :func:`~robopose.solver.angle.best_angle` does; a prismatic joint slides by
``d* = Σ w a·(t − e) / Σ w``, clamped. A leader whose prismatic followers carry targets slides by
``δ* = Σ w g·(t − e) / Σ w |g|²`` with ``g = Σ m a`` over the group (as in
:mod:`robopose.solver.coupled`); a revolute leader whose followers carry targets is left to the
polish (its chain-rule column is exact there). Every update is the exact in-limit minimum over
that joint, so a sweep never raises the weighted error of any problem.
"""

from __future__ import annotations

import math

import numpy as np

from robopose.solver.batch_frames import V3, Arr, frames, positions
from robopose.solver.kernel import PRISMATIC, REVOLUTE, Kernel
from robopose.solver.problem import Problem
from robopose.solver.rotation import rotation_about

TAU = 2.0 * math.pi


class Layout:
    """What a batch solve moves and measures, from a :class:`~robopose.solver.problem.Problem`.

    The entries are as there: each target's effector position (``count`` of them, placed by
    ``anchors``), then the world vectors of the orientation terms (placed by ``vectors``).
    ``active`` / ``reaches`` / ``turns`` / ``below`` / ``members`` / ``coupled`` /
    ``target_terms`` / ``frames`` / ``effectors`` as there; ``weights`` and ``roots`` per entry;
    ``needed`` the joints whose frames are computed; ``angle_length`` [m/rad] turns an angle into the length
    compared with the tolerance.
    """

    __slots__ = ("active", "anchors", "angle_length", "below", "count", "coupled", "effectors", "frames",
                 "members", "needed", "reaches", "roots", "target_terms", "turns", "vectors", "weights")

    def __init__(self, problem: Problem, needed: tuple[int, ...]) -> None:
        self.active: tuple[int, ...] = problem.active
        self.reaches: tuple[tuple[int, ...], ...] = problem.reaches
        self.turns: tuple[tuple[int, ...], ...] = problem.turns
        self.below: tuple[tuple[int, ...], ...] = problem.below
        self.members = problem.members
        self.coupled: tuple[bool, ...] = problem.coupled
        self.count: int = problem.count
        self.effectors: tuple[int, ...] = problem.effectors
        self.anchors = problem.anchors
        self.vectors = problem.vectors
        self.target_terms: tuple[tuple[int, ...], ...] = problem.target_terms
        self.frames = problem.frames
        self.weights: tuple[float, ...] = problem.weights
        self.roots: tuple[float, ...] = problem.roots
        self.angle_length: float = problem.angle_length
        self.needed = needed

    def entries(self, rots, pos) -> list[V3]:
        """The entries [m, or unit vectors] from :func:`~robopose.solver.batch_frames.frames`."""
        return positions(self.anchors, rots, pos, self.vectors)


def best_angles(q: Arr, c: Arr, s: Arr, lower: float, upper: float) -> Arr:
    """:func:`~robopose.solver.angle.best_angle` for arrays: the in-limit angle [rad] of least error."""
    phi = np.arctan2(s, c)
    phi[(c == 0.0) & (s == 0.0)] = 0.0  # no information: stay (atan2(0, −0) would be π)
    best = q + phi
    if lower == -math.inf and upper == math.inf:
        return best
    inside = (best >= lower) & (best <= upper)
    if inside.all():
        return best
    if math.isinf(lower):
        wrapped = best + np.floor((upper - best) / TAU) * TAU
    else:
        wrapped = best + np.ceil((lower - best) / TAU) * TAU
    bound = np.where(np.cos(lower - best) >= np.cos(upper - best), lower, upper)
    fits = np.clip(wrapped, lower, upper)
    return np.where(inside, best, np.where(wrapped <= upper, fits, bound))


def _turn(m, p: V3 | None, v: V3) -> V3:
    """``v`` turned by ``m`` about the point ``p`` (about the origin when None)."""
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = m
    if p is None:
        x, y, z = v
        return (r0 * x + r1 * y + r2 * z, r3 * x + r4 * y + r5 * z, r6 * x + r7 * y + r8 * z)
    px, py, pz = p
    x, y, z = v[0] - px, v[1] - py, v[2] - pz
    return (px + r0 * x + r1 * y + r2 * z, py + r3 * x + r4 * y + r5 * z, pz + r6 * x + r7 * y + r8 * z)


def complete(kernel: Kernel, q: Arr) -> None:
    """Set every follower row of ``q`` (joints × n) from its leader, in place."""
    mimic = kernel.mimic
    for f, lead, m, o in zip(mimic.followers, mimic.leaders, mimic.multipliers, mimic.offsets):
        q[f] = m * q[lead] + o


def sweep(kernel: Kernel, layout: Layout, q: Arr, goals: list[V3], root_first: bool) -> list[V3]:
    """One CCD sweep of every problem, in place on ``q`` (joints × n) towards ``goals`` (one
    point [m] per target, each an (n,) triple); returns the effector positions after it.

    Root first, the pivots and axes of the active joints below a moved joint are carried along
    with its effectors; tip first, a joint's frame depends only on ancestors not yet moved.
    """
    rots, pos, axes = frames(kernel, layout.needed, q)
    e = layout.entries(rots, pos)
    pos, axes = list(pos), list(axes)
    active = layout.active
    order = range(len(active)) if root_first else range(len(active) - 1, -1, -1)
    w = layout.weights
    for n in order:
        j = active[n]
        targets = layout.reaches[n]
        if layout.coupled[n]:
            if kernel.kind[j] == PRISMATIC:
                _slide_group(kernel, layout, q, n, goals)
                rots, pos, axes = frames(kernel, layout.needed, q)
                e = layout.entries(rots, pos)
                pos, axes = list(pos), list(axes)
            continue
        p, a = pos[j], axes[j]
        ax, ay, az = a
        old = q[j].copy()
        if kernel.kind[j] == REVOLUTE:
            px, py, pz = p
            cc: Arr = np.zeros_like(old)
            ss: Arr = np.zeros_like(old)
            for k in targets:
                ex, ey, ez = e[k]
                tx, ty, tz = goals[k]
                rx, ry, rz = ex - px, ey - py, ez - pz
                sx, sy, sz = tx - px, ty - py, tz - pz
                cross = ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx)
                along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
                dot = rx * sx + ry * sy + rz * sz - along
                if w[k] != 1.0:
                    cross, dot = w[k] * cross, w[k] * dot
                ss = ss + cross
                cc = cc + dot
            for i in layout.turns[n]:  # a term's vector turns with the joint, no lever arm: r = v, s = d
                rx, ry, rz = e[i]
                sx, sy, sz = goals[i]
                cross = ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx)
                along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
                dot = rx * sx + ry * sy + rz * sz - along
                ss = ss + w[i] * cross
                cc = cc + w[i] * dot
            new = best_angles(old, cc, ss, kernel.lower[j], kernel.upper[j])
            q[j] = new
            delta = new - old
            m = rotation_about(a, np.cos(delta), np.sin(delta))
            for k in targets:
                e[k] = _turn(m, p, e[k])
            for i in layout.turns[n]:
                e[i] = _turn(m, None, e[i])
            if root_first:
                for i in layout.below[n]:
                    pos[i] = _turn(m, p, pos[i])
                    axes[i] = _turn(m, None, axes[i])
            continue
        num = 0.0
        den = 0.0
        for k in targets:
            ex, ey, ez = e[k]
            tx, ty, tz = goals[k]
            num = num + w[k] * (ax * (tx - ex) + ay * (ty - ey) + az * (tz - ez))
            den += w[k]
        if den <= 0.0:  # its targets ask only for orientations, which a slide keeps
            continue
        new = np.clip(old + num / den, kernel.lower[j], kernel.upper[j])
        q[j] = new
        d = new - old
        dx, dy, dz = ax * d, ay * d, az * d
        for k in targets:
            x, y, z = e[k]
            e[k] = (x + dx, y + dy, z + dz)
        if root_first:
            for i in layout.below[n]:
                x, y, z = pos[i]
                pos[i] = (x + dx, y + dy, z + dz)
    complete(kernel, q)
    return e


def _slide_group(kernel: Kernel, layout: Layout, q: Arr, n: int, goals: list[V3]) -> None:
    """Move a prismatic leader whose followers carry targets to its exact best in-limit value
    (mirrors the prismatic case of :func:`robopose.solver.coupled.coupled_update`)."""
    j = layout.active[n]
    rots, pos, axes = frames(kernel, layout.needed, q)
    e = layout.entries(rots, pos)
    gains: dict[int, list] = {}
    for member, mult, mine in layout.members[n]:
        ax, ay, az = axes[member]
        for k in mine:
            g = gains.setdefault(k, [0.0, 0.0, 0.0])
            g[0], g[1], g[2] = g[0] + mult * ax, g[1] + mult * ay, g[2] + mult * az
    num = 0.0
    den = 0.0
    for k, (gx, gy, gz) in gains.items():
        ex, ey, ez = e[k]
        tx, ty, tz = goals[k]
        wk = layout.weights[k]
        num = num + wk * (gx * (tx - ex) + gy * (ty - ey) + gz * (tz - ez))
        den = den + wk * (gx * gx + gy * gy + gz * gz)
    step = np.divide(num, den, out=np.zeros_like(q[j]), where=den > 0.0)
    q[j] = np.clip(q[j] + step, kernel.lower[j], kernel.upper[j])
    complete(kernel, q)
