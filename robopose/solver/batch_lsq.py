"""The least-squares pieces of the batch polish, each float an (n,) array (one per problem):
the cost and worst error of the entries, the angle errors of orientation targets, the weighted
Jacobian columns, and the damped step solved by a Cholesky factorisation written out over the
arrays (mirroring :mod:`robopose.solver.polish` and :meth:`robopose.solver.problem.Problem.measure`).
"""

from __future__ import annotations

import numpy as np

from robopose.solver.batch_ccd import Layout
from robopose.solver.batch_frames import V3, Arr
from robopose.solver.kernel import REVOLUTE, Kernel


def measure(layout: Layout, e: list[V3], goals: list[V3]) -> tuple[Arr, Arr]:
    """``(cost, worst)`` per problem: Σ w |goal − entry|² [m²] over the entries, and the largest
    positively weighted distance [m] or angle [rad] × ``angle_length``."""
    cost: Arr | float = 0.0
    worst: Arr | float = 0.0
    count = layout.count
    for k, ((x, y, z), (tx, ty, tz), w) in enumerate(zip(e, goals, layout.weights)):
        d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
        cost = cost + w * d if w != 1.0 else cost + d
        if k < count and w > 0.0:
            worst = np.maximum(worst, d)
    worst = np.sqrt(worst)
    if layout.frames:
        worst = np.maximum(worst, layout.angle_length * angles(layout, e, goals).max(axis=0))
    return np.asarray(cost), np.asarray(worst)


def angles(layout: Layout, e: list[V3], goals: list[V3]) -> Arr:
    """(targets with terms, n): each such target's angle error [rad] (mirrors
    :meth:`robopose.solver.problem.Problem.angles`: the angle whose chord² is Σ f |v − d|²)."""
    out = []
    for _, entries, factors in layout.frames:
        chord2: Arr | float = 0.0
        for i, f in zip(entries, factors):
            (x, y, z), (tx, ty, tz) = e[i], goals[i]
            chord2 = chord2 + f * ((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
        out.append(2.0 * np.arcsin(np.minimum(1.0, np.sqrt(np.maximum(chord2, 0.0)) / 2.0)))
    return np.array(out)


def cholesky_solve(m: list[list[Arr]], b: list[Arr]) -> tuple[list[Arr], Arr]:
    """Solve ``m x = b`` for every problem; also a mask of those whose ``m`` was not positive."""
    n = len(b)
    low: list[list] = [[None] * n for _ in range(n)]
    bad = np.zeros(b[0].shape, dtype=bool)
    for i in range(n):
        for k in range(i + 1):
            acc = m[i][k]
            for t in range(k):
                acc = acc - low[i][t] * low[k][t]
            if k == i:
                bad |= ~(acc > 0.0)
                low[i][i] = np.sqrt(np.where(acc > 0.0, acc, 1.0))
            else:
                low[i][k] = acc / low[k][k]
    y: list = [None] * n
    for i in range(n):
        acc = b[i]
        for t in range(i):
            acc = acc - low[i][t] * y[t]
        y[i] = acc / low[i][i]
    for i in range(n - 1, -1, -1):
        acc = y[i]
        for t in range(i + 1, n):
            acc = acc - low[t][i] * y[t]
        y[i] = acc / low[i][i]
    return y, bad


def damped_step(cols: list[list], r: list[Arr], lam: Arr) -> tuple[list[Arr], Arr]:
    """``dq`` minimising ``|r − J dq|² + lam |dq|²``, ``J`` by columns (None: a zero entry)."""
    m, a = len(r), len(cols)
    zero = np.zeros_like(lam)
    if m <= a:  # task space: dq = Jᵀ (J Jᵀ + lam I)⁻¹ r
        mat = [[zero] * m for _ in range(m)]
        for i in range(m):
            for k in range(i + 1):
                acc = lam if i == k else zero
                for c in cols:
                    if c[i] is not None and c[k] is not None:
                        acc = acc + c[i] * c[k]
                mat[i][k] = mat[k][i] = acc
        y, bad = cholesky_solve(mat, r)
        dq = []
        for c in cols:
            acc = zero
            for i in range(m):
                if c[i] is not None:
                    acc = acc + c[i] * y[i]
            dq.append(acc)
        return dq, bad
    mat = [[zero] * a for _ in range(a)]
    rhs = []
    for f in range(a):
        for g in range(f + 1):
            acc = lam if f == g else zero
            for ci, di in zip(cols[f], cols[g]):
                if ci is not None and di is not None:
                    acc = acc + ci * di
            mat[f][g] = mat[g][f] = acc
        acc = zero
        for ci, ri in zip(cols[f], r):
            if ci is not None:
                acc = acc + ci * ri
        rhs.append(acc)
    return cholesky_solve(mat, rhs)


def columns(kernel: Kernel, layout: Layout, pos, axes, e: list[V3]) -> list[list]:
    """The weighted Jacobian, one column (3 rows per target, None where zero) per active joint."""
    roots = layout.roots
    rows = 3 * len(layout.weights)
    cols = []
    for n, j in enumerate(layout.active):
        col: list = [None] * rows
        group = layout.members[n] if layout.coupled[n] else ((j, 1.0, layout.reaches[n]),)
        revolute = kernel.kind[j] == REVOLUTE
        for member, mult, mine in group:
            ax, ay, az = axes[member]
            px, py, pz = pos[member]
            rows_of: list[tuple[int, tuple]] = []
            for k in mine:
                if revolute:
                    ex, ey, ez = e[k]
                    vx, vy, vz = ex - px, ey - py, ez - pz
                    rows_of.append((k, (ay * vz - az * vy, az * vx - ax * vz, ax * vy - ay * vx)))
                    for i in layout.target_terms[k]:  # a term's vector: a × v, no lever arm
                        vx, vy, vz = e[i]
                        rows_of.append((i, (ay * vz - az * vy, az * vx - ax * vz, ax * vy - ay * vx)))
                elif layout.weights[k] > 0.0:
                    rows_of.append((k, (ax, ay, az)))
            for i, entry in rows_of:
                w = mult * roots[i]
                for c in range(3):
                    v = entry[c] if w == 1.0 else w * entry[c]
                    col[3 * i + c] = v if col[3 * i + c] is None else col[3 * i + c] + v
        cols.append(col)
    return cols
