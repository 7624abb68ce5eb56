"""Compiled forward kinematics, entries and errors: :meth:`Kernel.frames`,
:meth:`Problem.positions` and :meth:`Problem.measure` over arrays, the same arithmetic in the
same order.

Frames are arrays: rotations ``(n, 9)`` row-major, origins ``(n, 3)`` [m], unit axes ``(n, 3)``.
The kernel's constants come packed by :mod:`robopose.solver.compiled.pack`: ``ints`` ``(n, 4)``
(kind, parent, axis column or −1, wrap kind), ``geo`` ``(n, 33)`` (``K``, ``D``, ``S``, origin,
axis) and ``lim`` ``(n, 3)`` (lower, upper, the axis's sign).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robopose.solver import orientation
from robopose.solver.kernel import PRISMATIC, REVOLUTE


@njit(cache=True)
def frames(ints, geo, lim, q, rots, pos, axes):
    """World rotation, origin [m] and axis of every joint frame for joint values ``q``, into
    ``rots``, ``pos`` and ``axes``."""
    n = ints.shape[0]
    for i in range(n):
        kind, p, column = ints[i, 0], ints[i, 1], ints[i, 2]
        if column >= 0:
            if p < 0:
                a0, a1, a2, a3, a4, a5, a6, a7, a8 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
                t0 = t1 = t2 = 0.0
            else:
                a0, a1, a2 = rots[p, 0], rots[p, 1], rots[p, 2]
                a3, a4, a5 = rots[p, 3], rots[p, 4], rots[p, 5]
                a6, a7, a8 = rots[p, 6], rots[p, 7], rots[p, 8]
                t0, t1, t2 = pos[p, 0], pos[p, 1], pos[p, 2]
            x, y, z = geo[i, 27], geo[i, 28], geo[i, 29]
            pos[i, 0] = t0 + a0 * x + a1 * y + a2 * z
            pos[i, 1] = t1 + a3 * x + a4 * y + a5 * z
            pos[i, 2] = t2 + a6 * x + a7 * y + a8 * z
            sign = lim[i, 2]
            cq, sq = math.cos(q[i]), sign * math.sin(q[i])
            r = rots[i]
            if column == 2:
                r[0], r[1], r[2] = cq * a0 + sq * a1, cq * a1 - sq * a0, a2
                r[3], r[4], r[5] = cq * a3 + sq * a4, cq * a4 - sq * a3, a5
                r[6], r[7], r[8] = cq * a6 + sq * a7, cq * a7 - sq * a6, a8
                axes[i, 0], axes[i, 1], axes[i, 2] = sign * a2, sign * a5, sign * a8
            elif column == 1:
                r[0], r[1], r[2] = cq * a0 - sq * a2, a1, sq * a0 + cq * a2
                r[3], r[4], r[5] = cq * a3 - sq * a5, a4, sq * a3 + cq * a5
                r[6], r[7], r[8] = cq * a6 - sq * a8, a7, sq * a6 + cq * a8
                axes[i, 0], axes[i, 1], axes[i, 2] = sign * a1, sign * a4, sign * a7
            else:
                r[0], r[1], r[2] = a0, cq * a1 + sq * a2, cq * a2 - sq * a1
                r[3], r[4], r[5] = a3, cq * a4 + sq * a5, cq * a5 - sq * a4
                r[6], r[7], r[8] = a6, cq * a7 + sq * a8, cq * a8 - sq * a7
                axes[i, 0], axes[i, 1], axes[i, 2] = sign * a0, sign * a3, sign * a6
            continue
        g = geo[i]
        if kind == REVOLUTE:
            cq, sq = math.cos(q[i]), math.sin(q[i])
            b0 = g[0] + cq * g[9] + sq * g[18]
            b1 = g[1] + cq * g[10] + sq * g[19]
            b2 = g[2] + cq * g[11] + sq * g[20]
            b3 = g[3] + cq * g[12] + sq * g[21]
            b4 = g[4] + cq * g[13] + sq * g[22]
            b5 = g[5] + cq * g[14] + sq * g[23]
            b6 = g[6] + cq * g[15] + sq * g[24]
            b7 = g[7] + cq * g[16] + sq * g[25]
            b8 = g[8] + cq * g[17] + sq * g[26]
            x, y, z = g[27], g[28], g[29]
        else:
            b0, b1, b2, b3, b4, b5, b6, b7, b8 = g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8]
            x, y, z = g[27], g[28], g[29]
            if kind == PRISMATIC:
                v = q[i]
                x, y, z = x + g[30] * v, y + g[31] * v, z + g[32] * v
        ux, uy, uz = g[30], g[31], g[32]
        if p < 0:
            r = rots[i]
            r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8] = b0, b1, b2, b3, b4, b5, b6, b7, b8
            pos[i, 0], pos[i, 1], pos[i, 2] = x, y, z
            axes[i, 0], axes[i, 1], axes[i, 2] = ux, uy, uz
            continue
        a0, a1, a2 = rots[p, 0], rots[p, 1], rots[p, 2]
        a3, a4, a5 = rots[p, 3], rots[p, 4], rots[p, 5]
        a6, a7, a8 = rots[p, 6], rots[p, 7], rots[p, 8]
        r = rots[i]
        r[0] = a0 * b0 + a1 * b3 + a2 * b6
        r[1] = a0 * b1 + a1 * b4 + a2 * b7
        r[2] = a0 * b2 + a1 * b5 + a2 * b8
        r[3] = a3 * b0 + a4 * b3 + a5 * b6
        r[4] = a3 * b1 + a4 * b4 + a5 * b7
        r[5] = a3 * b2 + a4 * b5 + a5 * b8
        r[6] = a6 * b0 + a7 * b3 + a8 * b6
        r[7] = a6 * b1 + a7 * b4 + a8 * b7
        r[8] = a6 * b2 + a7 * b5 + a8 * b8
        pos[i, 0] = pos[p, 0] + a0 * x + a1 * y + a2 * z
        pos[i, 1] = pos[p, 1] + a3 * x + a4 * y + a5 * z
        pos[i, 2] = pos[p, 2] + a6 * x + a7 * y + a8 * z
        axes[i, 0] = a0 * ux + a1 * uy + a2 * uz
        axes[i, 1] = a3 * ux + a4 * uy + a5 * uz
        axes[i, 2] = a6 * ux + a7 * uy + a8 * uz


@njit(cache=True)
def complete(followers, rules, q):
    """Every mimic follower set from its leader, in place: ``followers`` ``(f, 2)`` (follower,
    leader), ``rules`` ``(f, 2)`` (multiplier, offset)."""
    for k in range(followers.shape[0]):
        q[followers[k, 0]] = rules[k, 0] * q[followers[k, 1]] + rules[k, 1]


@njit(cache=True)
def positions(anchor_joints, anchor_points, vector_joints, vectors, rots, pos, e):
    """The entries into ``e``: each target's effector position [m], then each term's world vector."""
    count = anchor_joints.shape[0]
    for k in range(count):
        j = anchor_joints[k]
        x, y, z = anchor_points[k, 0], anchor_points[k, 1], anchor_points[k, 2]
        r = rots[j]
        e[k, 0] = pos[j, 0] + r[0] * x + r[1] * y + r[2] * z
        e[k, 1] = pos[j, 1] + r[3] * x + r[4] * y + r[5] * z
        e[k, 2] = pos[j, 2] + r[6] * x + r[7] * y + r[8] * z
    for v in range(vector_joints.shape[0]):
        j = vector_joints[v]
        x, y, z = vectors[v, 0], vectors[v, 1], vectors[v, 2]
        r = rots[j]
        e[count + v, 0] = r[0] * x + r[1] * y + r[2] * z
        e[count + v, 1] = r[3] * x + r[4] * y + r[5] * z
        e[count + v, 2] = r[6] * x + r[7] * y + r[8] * z


chord_angle = njit(cache=True)(orientation.chord_angle)  # the Python function, compiled


@njit(cache=True)
def measure(e, points, weights, count, frame_starts, frame_entries, frame_factors, angle_length):
    """``(cost [m²], worst [m])`` of entries ``e``, as :meth:`Problem.measure`."""
    total = 0.0
    out = 0.0
    frames_count = frame_starts.shape[0] - 1
    if frames_count > 0:
        squares = np.empty(e.shape[0])
        for i in range(e.shape[0]):
            dx, dy, dz = e[i, 0] - points[i, 0], e[i, 1] - points[i, 1], e[i, 2] - points[i, 2]
            d = dx * dx + dy * dy + dz * dz
            squares[i] = d
            w = weights[i]
            total += w * d
            if i < count and w > 0.0 and d > out:
                out = d
        chord2 = 0.0
        for f in range(frames_count):
            c2 = 0.0
            for t in range(frame_starts[f], frame_starts[f + 1]):
                c2 += frame_factors[t] * squares[frame_entries[t]]
            if c2 > chord2:
                chord2 = c2
        distance = math.sqrt(out)
        angle = angle_length * chord_angle(chord2)
        return total, angle if angle > distance else distance
    for i in range(e.shape[0]):
        dx, dy, dz = e[i, 0] - points[i, 0], e[i, 1] - points[i, 1], e[i, 2] - points[i, 2]
        d = dx * dx + dy * dy + dz * dz
        w = weights[i]
        total += w * d
        if w > 0.0 and d > out:
            out = d
    return total, math.sqrt(out)


@njit(cache=True)
def measured(data, e):
    """:func:`measure` of the entries ``e`` of the problem ``data``
    (:func:`~robopose.solver.compiled.pack.problem_arrays`)."""
    return measure(e, data[4], data[5], data[0].shape[0], data[7], data[8], data[9], data[10])
