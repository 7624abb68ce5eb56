"""The compiled polish: :func:`robopose.solver.polish.polish` (and its one-point form,
:func:`robopose.solver.polish_point.polish_point`) over arrays, the same damping schedule,
active set, whole-turn wrap and stops.

The damped systems are solved as the Python polish solves them (cofactors for three rows, a
Cholesky factorisation in the smaller of joint and task space otherwise) except that systems
larger than 3×3 both ways, which the Python polish hands to numpy's LU solver, are also
factorised by Cholesky here: the same step to rounding. No clearance constraint, and no mimic
group carrying a target (the Python polish does those).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robopose.solver import damped
from robopose.solver import polish as python_polish
from robopose.solver.compiled.forward import complete, frames, measured, positions
from robopose.solver.polish import INITIAL_DAMPING, SQRT2, SQRT_HALF, STATIONARY, TAU


@njit(cache=True)
def _cholesky_solve(m, b, size, low, y):
    """Solve ``m x = b`` (the leading ``size`` × ``size`` block) into ``y``; False when ``m`` is
    not positive definite. ``low`` is work space."""
    for i in range(size):
        for k in range(i + 1):
            acc = m[i, k]
            for t in range(k):
                acc -= low[i, t] * low[k, t]
            if k == i:
                if acc <= 0.0:
                    return False
                low[i, i] = math.sqrt(acc)
            else:
                low[i, k] = acc / low[k, k]
    for i in range(size):
        acc = b[i]
        for t in range(i):
            acc -= low[i, t] * y[t]
        y[i] = acc / low[i, i]
    for i in range(size - 1, -1, -1):
        acc = y[i]
        for t in range(i + 1, size):
            acc -= low[t, i] * y[t]
        y[i] = acc / low[i, i]
    return True


@njit(cache=True)
def damped_step(cols, r, rows, free, count, lam, dq, mat, low, rhs, y):
    """``dq[:count]`` minimising ``|r − J dq|² + lam |dq|²`` for the columns ``cols[free[:count]]``
    over the first ``rows`` rows (:class:`robopose.solver.damped.DampedSystem`); False when the
    system is singular. ``mat``, ``low``, ``rhs`` and ``y`` are work space."""
    if rows == 3:
        xx = yy = zz = lam
        xy = xz = yz = 0.0
        for a in range(count):
            f = free[a]
            cx, cy, cz = cols[f, 0], cols[f, 1], cols[f, 2]
            xx += cx * cx
            yy += cy * cy
            zz += cz * cz
            xy += cx * cy
            xz += cx * cz
            yz += cy * cz
        solved = solve3(xx, yy, zz, xy, xz, yz, (r[0], r[1], r[2]))
        if solved is None:
            return False
        ux, uy, uz = solved
        for a in range(count):
            f = free[a]
            dq[a] = cols[f, 0] * ux + cols[f, 1] * uy + cols[f, 2] * uz
        return True
    if rows <= count:  # task space: dq = Jᵀ (J Jᵀ + lam I)⁻¹ r
        for a in range(rows):
            for b in range(rows):
                acc = 0.0
                for c in range(count):
                    f = free[c]
                    acc += cols[f, a] * cols[f, b]
                mat[a, b] = acc
            mat[a, a] += lam
            rhs[a] = r[a]
        if not _cholesky_solve(mat, rhs, rows, low, y):
            return False
        for c in range(count):
            f = free[c]
            acc = 0.0
            for a in range(rows):
                acc += cols[f, a] * y[a]
            dq[c] = acc
        return True
    for a in range(count):  # joint space: (Jᵀ J + lam I) dq = Jᵀ r
        fa = free[a]
        for b in range(count):
            fb = free[b]
            acc = 0.0
            for t in range(rows):
                acc += cols[fa, t] * cols[fb, t]
            mat[a, b] = acc
        mat[a, a] += lam
        acc = 0.0
        for t in range(rows):
            acc += cols[fa, t] * r[t]
        rhs[a] = acc
    return _cholesky_solve(mat, rhs, count, low, dq)


# the Python functions, compiled
wraps = njit(cache=True)(python_polish.wraps)
solve3 = njit(cache=True)(damped.solve3)


@njit(cache=True)
def _rows(layout, data, e, count, frames_count, r):
    """The residual: ``√w (t − e)`` per target, then each frame's rows (see the Python polish)."""
    points, roots, frame_starts, frame_entries = data[4], data[6], data[7], data[8]
    for k in range(count):
        w = roots[k]
        r[3 * k] = w * (points[k, 0] - e[k, 0])
        r[3 * k + 1] = w * (points[k, 1] - e[k, 1])
        r[3 * k + 2] = w * (points[k, 2] - e[k, 2])
    for f in range(frames_count):
        b = 3 * (count + f)
        start, stop = frame_starts[f], frame_starts[f + 1]
        if stop - start == 1:
            i = frame_entries[start]
            w = roots[i]
            r[b] = w * (points[i, 0] - e[i, 0])
            r[b + 1] = w * (points[i, 1] - e[i, 1])
            r[b + 2] = w * (points[i, 2] - e[i, 2])
            continue
        sx = sy = sz = 0.0
        for t in range(start, stop):
            i = frame_entries[t]
            vx, vy, vz = e[i, 0], e[i, 1], e[i, 2]
            dx, dy, dz = points[i, 0], points[i, 1], points[i, 2]
            sx += vy * dz - vz * dy
            sy += vz * dx - vx * dz
            sz += vx * dy - vy * dx
        w = roots[frame_entries[start]] * SQRT_HALF
        r[b], r[b + 1], r[b + 2] = w * sx, w * sy, w * sz


@njit(cache=True)
def _columns(layout, data, pos, axes, e, count, cols):
    """The Jacobian's column per active joint, into ``cols``; returns the mean squared column."""
    active, revolute, reach_starts, reaches, spun_starts, spun = (
        layout[0], layout[1], layout[2], layout[3], layout[8], layout[9])
    roots, frame_starts, frame_entries = data[6], data[7], data[8]
    joints = active.shape[0]
    scale = 0.0
    for n in range(joints):
        j = active[n]
        col = cols[n]
        col[:] = 0.0
        ax, ay, az = axes[j, 0], axes[j, 1], axes[j, 2]
        if revolute[n]:
            px, py, pz = pos[j, 0], pos[j, 1], pos[j, 2]
            for t in range(reach_starts[n], reach_starts[n + 1]):
                k = reaches[t]
                w = roots[k]
                vx, vy, vz = e[k, 0] - px, e[k, 1] - py, e[k, 2] - pz
                col[3 * k] = w * (ay * vz - az * vy)
                col[3 * k + 1] = w * (az * vx - ax * vz)
                col[3 * k + 2] = w * (ax * vy - ay * vx)
            for t in range(spun_starts[n], spun_starts[n + 1]):
                f = spun[t]
                b = 3 * (count + f)
                i = frame_entries[frame_starts[f]]
                if frame_starts[f + 1] - frame_starts[f] > 1:  # a whole orientation: rows √(2w) a
                    w = roots[i] * SQRT2
                    col[b], col[b + 1], col[b + 2] = w * ax, w * ay, w * az
                else:  # d(R v)/dδ = a × v for the direction's world vector v
                    w = roots[i]
                    vx, vy, vz = e[i, 0], e[i, 1], e[i, 2]
                    col[b] = w * (ay * vz - az * vy)
                    col[b + 1] = w * (az * vx - ax * vz)
                    col[b + 2] = w * (ax * vy - ay * vx)
        else:
            for t in range(reach_starts[n], reach_starts[n + 1]):
                k = reaches[t]
                w = roots[k]
                col[3 * k], col[3 * k + 1], col[3 * k + 2] = w * ax, w * ay, w * az
        squares = 0.0
        for t in range(col.shape[0]):
            squares += col[t] * col[t]
        scale += squares
    scale = scale / joints
    return scale if scale != 0.0 else 1.0


@njit(cache=True)
def _drop_still_rows(r, cols, joints):
    """Rows no joint moves (the normal of a planar arm) moved out of the leading rows, which the
    step then uses; returns how many rows are left."""
    rows = 0
    for t in range(r.shape[0]):
        moved = False
        for n in range(joints):
            if cols[n, t] != 0.0:
                moved = True
                break
        if moved:
            r[rows] = r[t]
            for n in range(joints):
                cols[n, rows] = cols[n, t]
            rows += 1
    return rows


@njit(cache=True)
def polish(kernel, layout, data, q, tol, max_steps, pos, axes, e, cost, worst):
    """Damped Gauss–Newton steps on ``q`` (in place) from the origins ``pos``, axes ``axes`` and
    entries ``e`` of ``q`` with their ``cost`` and ``worst``, until every target is within ``tol``
    [m]; returns ``(cost, worst, steps)``, the entries after the last accepted step in ``e``."""
    ints, lim, followers, rules = kernel[0], kernel[2], kernel[3], kernel[4]
    active = layout[0]
    joints = active.shape[0]
    if joints == 0:
        return cost, worst, 0
    count = data[0].shape[0]
    frames_count = data[7].shape[0] - 1
    size = 3 * (count + frames_count)
    n = q.shape[0]
    r = np.empty(size)
    cols = np.empty((joints, size))
    free = np.empty(joints, dtype=np.int64)
    dq = np.empty(joints)
    side = max(size, joints)
    mat, low = np.empty((side, side)), np.zeros((side, side))
    rhs, y = np.empty(side), np.empty(side)
    trial = np.empty(n)
    rots2, pos2, axes2 = np.empty((n, 9)), np.empty((n, 3)), np.empty((n, 3))
    e2 = np.empty_like(e)
    left = np.empty(size)
    mu = INITIAL_DAMPING
    steps = 0
    slow = 0
    while worst > tol and steps < max_steps:
        steps += 1
        _rows(layout, data, e, count, frames_count, r)
        scale = _columns(layout, data, pos, axes, e, count, cols)
        rows = _drop_still_rows(r, cols, joints) if size > 3 else size
        bound = False  # some joint on a limit, which the active set may have to hold
        for f in range(joints):
            j = active[f]
            if q[j] <= lim[j, 0] or q[j] >= lim[j, 1]:
                bound = True
        accepted = stationary = rejected = False
        while mu < 1e6 and not stationary:
            for f in range(joints):
                free[f] = f
            count_free = joints
            solved = True
            while True:
                solved = damped_step(cols, r, rows, free, count_free, mu * scale, dq, mat, low, rhs, y)
                if not solved or not bound:
                    break
                kept = 0
                for a in range(count_free):
                    f, d = free[a], dq[a]
                    j = active[f]
                    v, lo, hi = q[j], lim[j, 0], lim[j, 1]
                    outwards = (d < 0.0 and v <= lo) or (d > 0.0 and v >= hi)
                    if outwards and not wraps(ints[j, 3], v + d, lo, hi):  # pinned on its limit
                        continue
                    free[kept] = f
                    kept += 1
                if kept == count_free:
                    break
                count_free = kept
                if count_free == 0:  # all held by limits; more damping turns the step towards the gradient
                    solved = False
                    break
            if not solved:
                mu *= 10.0
                continue
            trial[:] = q
            for a in range(count_free):
                j = active[free[a]]
                lo, hi = lim[j, 0], lim[j, 1]
                v = q[j] + dq[a]
                if v < lo:
                    v = v + TAU if wraps(ints[j, 3], v, lo, hi) else lo
                elif v > hi:
                    v = v - TAU if wraps(ints[j, 3], v, lo, hi) else hi
                trial[j] = v
            complete(followers, rules, trial)
            if rejected and mu <= 1e-2:
                left[:rows] = r[:rows]
                for a in range(count_free):
                    f, d = free[a], dq[a]
                    for t in range(rows):
                        left[t] -= cols[f, t] * d
                before = after = 0.0
                for t in range(rows):
                    before += r[t] * r[t]
                    after += left[t] * left[t]
                if before - after <= STATIONARY * cost:
                    # Even the linear model sees no way down: a saddle, a limit or the closest point.
                    stationary = True
                    break
            frames(ints, kernel[1], lim, trial, rots2, pos2, axes2)
            positions(data[0], data[1], data[2], data[3], rots2, pos2, e2)
            cost2, worst2 = measured(data, e2)
            if cost2 < cost:
                slow = slow + 1 if cost2 > 0.5 * cost else 0
                q[:] = trial
                pos[:] = pos2
                axes[:] = axes2
                e[:] = e2
                cost, worst = cost2, worst2
                mu = max(mu * 0.1, 1e-9)
                accepted = True
                break
            rejected = True
            mu *= 10.0
        if not accepted or slow >= 4:
            break
    return cost, worst, steps
