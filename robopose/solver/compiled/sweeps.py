"""Compiled CCD sweeps: :mod:`robopose.solver.ccd` and :mod:`robopose.solver.ccd_point` over
arrays, the same closed-form moves in the same order.

``kernel`` is the tuple :func:`~robopose.solver.compiled.pack.kernel_arrays` makes, ``layout``
and ``data`` those of :func:`~robopose.solver.compiled.pack.problem_arrays`; ``rots``, ``pos``,
``axes`` and ``e`` are work arrays the sweep fills (frames, then the entries it carries along).
A mimic group that carries a target is not handled here (the Python sweep does it).
"""

from __future__ import annotations

import math

from numba import njit

from robopose.solver import angle, ccd_point, rotation
from robopose.solver.compiled.forward import complete, frames, measured, positions

# The Python functions themselves, compiled: one source for both paths.
best_angle = njit(cache=True)(angle.best_angle)
rotation_about = njit(cache=True)(rotation.rotation_about)
still = njit(cache=True)(ccd_point.still)


@njit(cache=True)
def update(kernel, layout, data, q, n, e, px, py, pz, ax, ay, az):
    """Move the ``n``-th active joint to its best value (:func:`robopose.solver.ccd._update`):
    ``(True, cos δ, sin δ)`` for a turn by ``δ``, ``(False, d, 0)`` for a slide by ``d`` [m]."""
    lim = kernel[2]
    active, revolute, reach_starts, reaches, turn_starts, turns = (
        layout[0], layout[1], layout[2], layout[3], layout[4], layout[5])
    points, weights = data[4], data[5]
    j = active[n]
    old = q[j]
    if revolute[n]:
        cc = ss = 0.0
        for t in range(reach_starts[n], reach_starts[n + 1]):
            k = reaches[t]
            w = weights[k]
            rx, ry, rz = e[k, 0] - px, e[k, 1] - py, e[k, 2] - pz
            sx, sy, sz = points[k, 0] - px, points[k, 1] - py, points[k, 2] - pz
            ss += w * (ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx))
            along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
            cc += w * (rx * sx + ry * sy + rz * sz - along)
        for t in range(turn_starts[n], turn_starts[n + 1]):
            i = turns[t]
            w = weights[i]
            rx, ry, rz = e[i, 0], e[i, 1], e[i, 2]
            sx, sy, sz = points[i, 0], points[i, 1], points[i, 2]
            ss += w * (ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx))
            along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
            cc += w * (rx * sx + ry * sy + rz * sz - along)
        new = best_angle(old, cc, ss, lim[j, 0], lim[j, 1])
        q[j] = new
        delta = new - old
        return True, math.cos(delta), math.sin(delta)
    num = den = 0.0
    for t in range(reach_starts[n], reach_starts[n + 1]):
        k = reaches[t]
        w = weights[k]
        tx, ty, tz = points[k, 0] - e[k, 0], points[k, 1] - e[k, 1], points[k, 2] - e[k, 2]
        num += w * (ax * tx + ay * ty + az * tz)
        den += w
    if den <= 0.0:
        return False, 0.0, 0.0
    new = min(max(old + num / den, lim[j, 0]), lim[j, 1])
    q[j] = new
    return False, new - old, 0.0


@njit(cache=True)
def _turn(points, index, start, stop, px, py, pz, r):
    """Turn ``points[index[start:stop]]`` by the rotation ``r`` (nine floats) about ``p``."""
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = r
    for t in range(start, stop):
        k = index[t]
        x, y, z = points[k, 0] - px, points[k, 1] - py, points[k, 2] - pz
        points[k, 0] = px + r0 * x + r1 * y + r2 * z
        points[k, 1] = py + r3 * x + r4 * y + r5 * z
        points[k, 2] = pz + r6 * x + r7 * y + r8 * z


@njit(cache=True)
def _slide(points, index, start, stop, dx, dy, dz):
    """Move ``points[index[start:stop]]`` by ``(dx, dy, dz)`` [m]."""
    for t in range(start, stop):
        k = index[t]
        points[k, 0] += dx
        points[k, 1] += dy
        points[k, 2] += dz


@njit(cache=True)
def _fresh(kernel, data, q, rots, pos, axes, e):
    """Frames and entries of ``q``."""
    frames(kernel[0], kernel[1], kernel[2], q, rots, pos, axes)
    positions(data[0], data[1], data[2], data[3], rots, pos, e)


@njit(cache=True)
def sweep_root_first(kernel, layout, data, q, rots, pos, axes, e):
    """One root-first sweep on ``q`` (:func:`robopose.solver.ccd.sweep_root_first`), leaving in
    ``e`` the entries and in ``pos`` and ``axes`` the active joints' origins and axes as the
    sweep carried them (a slide moves its own origin too, for the polish)."""
    _fresh(kernel, data, q, rots, pos, axes, e)
    active, reach_starts, reaches, turn_starts, turns, below_starts, below = (
        layout[0], layout[2], layout[3], layout[4], layout[5], layout[6], layout[7])
    for n in range(active.shape[0]):
        j = active[n]
        px, py, pz = pos[j, 0], pos[j, 1], pos[j, 2]
        ax, ay, az = axes[j, 0], axes[j, 1], axes[j, 2]
        turned, c, s = update(kernel, layout, data, q, n, e, px, py, pz, ax, ay, az)
        if not turned:
            dx, dy, dz = ax * c, ay * c, az * c
            _slide(e, reaches, reach_starts[n], reach_starts[n + 1], dx, dy, dz)
            pos[j, 0], pos[j, 1], pos[j, 2] = px + dx, py + dy, pz + dz
            _slide(pos, below, below_starts[n], below_starts[n + 1], dx, dy, dz)
            continue
        if c == 1.0 and s == 0.0:
            continue
        r = rotation_about((ax, ay, az), c, s)
        _turn(e, reaches, reach_starts[n], reach_starts[n + 1], px, py, pz, r)
        _turn(e, turns, turn_starts[n], turn_starts[n + 1], 0.0, 0.0, 0.0, r)
        _turn(pos, below, below_starts[n], below_starts[n + 1], px, py, pz, r)
        _turn(axes, below, below_starts[n], below_starts[n + 1], 0.0, 0.0, 0.0, r)
    complete(kernel[3], kernel[4], q)


@njit(cache=True)
def sweep_tip_first(kernel, layout, data, q, rots, pos, axes, e):
    """One tip-first sweep on ``q`` (:func:`robopose.solver.ccd.sweep_tip_first`), entries into ``e``."""
    _fresh(kernel, data, q, rots, pos, axes, e)
    active, reach_starts, reaches, turn_starts, turns = layout[0], layout[2], layout[3], layout[4], layout[5]
    for n in range(active.shape[0] - 1, -1, -1):
        j = active[n]
        px, py, pz = pos[j, 0], pos[j, 1], pos[j, 2]
        ax, ay, az = axes[j, 0], axes[j, 1], axes[j, 2]
        turned, c, s = update(kernel, layout, data, q, n, e, px, py, pz, ax, ay, az)
        if not turned:
            _slide(e, reaches, reach_starts[n], reach_starts[n + 1], ax * c, ay * c, az * c)
        elif c != 1.0 or s != 0.0:
            r = rotation_about((ax, ay, az), c, s)
            _turn(e, reaches, reach_starts[n], reach_starts[n + 1], px, py, pz, r)
            _turn(e, turns, turn_starts[n], turn_starts[n + 1], 0.0, 0.0, 0.0, r)
    complete(kernel[3], kernel[4], q)


@njit(cache=True)
def settled(kernel, layout, data, pos, axes, e):
    """:func:`robopose.solver.ccd_point.settled` for one point target."""
    active, revolute = layout[0], layout[1]
    points = data[4]
    target = (points[0, 0], points[0, 1], points[0, 2])
    effector = (e[0, 0], e[0, 1], e[0, 2])
    for n in range(active.shape[0]):
        j = active[n]
        axis, pivot = (axes[j, 0], axes[j, 1], axes[j, 2]), (pos[j, 0], pos[j, 1], pos[j, 2])
        if not still(axis, pivot, effector, target, revolute[n] != 0, kernel[5]):
            return False
    return True


@njit(cache=True)
def sweep(kernel, layout, data, q, root_first, rots, pos, axes, e):
    """One sweep in either order."""
    if root_first:
        sweep_root_first(kernel, layout, data, q, rots, pos, axes, e)
    else:
        sweep_tip_first(kernel, layout, data, q, rots, pos, axes, e)


@njit(cache=True)
def ccd(kernel, layout, data, q, root_first, tol, budget, stall, rots, pos, axes, e):
    """Sweeps until within ``tol`` [m], ``budget`` sweeps, or a sweep gains less than the
    fraction ``stall`` (:func:`robopose.solver.ik._ccd`); returns the sweeps run, with the
    entries after the last in ``e`` (the start's when none ran)."""
    cost = math.inf
    sweeps = 0
    while sweeps < budget:
        sweep(kernel, layout, data, q, root_first, rots, pos, axes, e)
        sweeps += 1
        new, worst = measured(data, e)
        if worst <= tol or new > cost * (1.0 - stall):
            break
        cost = new
    if sweeps == 0:
        _fresh(kernel, data, q, rots, pos, axes, e)
    return sweeps


@njit(cache=True)
def root_first_sweeps(kernel, layout, data, q, tol, budget, stall, rots, pos, axes, e):
    """:func:`robopose.solver.ccd_point.root_first_sweeps` for one point target: returns
    ``(sweeps, settled, cost, worst)``, the frames the last sweep carried left in ``pos``,
    ``axes`` and ``e``."""
    cost = math.inf
    sweeps = 0
    while True:
        sweep_root_first(kernel, layout, data, q, rots, pos, axes, e)
        sweeps += 1
        new, worst = measured(data, e)
        if worst <= tol:
            break
        if sweeps == 1 and settled(kernel, layout, data, pos, axes, e):
            return sweeps, True, new, worst
        if sweeps >= budget or new > cost * (1.0 - stall):
            break
        cost = new
    return sweeps, False, new, worst
