"""The CCD sweeps of :mod:`robopose.solver.ccd` for one point target.

A problem of one point target (no orientation terms, no mimic group carrying it; see
:func:`~robopose.solver.polish_point.applies`) is the commonest, and for it the general sweep's
per-joint calls (the update, the rotation, the turns of the effectors and of the frames below)
and their loops over one target cost more than the arithmetic. These sweeps do the same
arithmetic in the same order, inline, and so return the same joint values and position.
"""

from __future__ import annotations

import math

from robopose.solver.angle import best_angle
from robopose.solver.kernel import REVOLUTE, Kernel, Vec3
from robopose.solver.problem import Problem
from robopose.solver.rotation import rotation_about


def _start(kernel: Kernel, problem: Problem, q: list[float]):
    """The origins [m] and axes of ``q``'s joint frames (fresh lists the sweep may change) and the
    effector's position [m]."""
    rots, pos, axes = kernel.frames(q)
    joint, (ox, oy, oz) = problem.anchors[0]
    r, t = rots[joint], pos[joint]
    e = (t[0] + r[0] * ox + r[1] * oy + r[2] * oz, t[1] + r[3] * ox + r[4] * oy + r[5] * oz,
         t[2] + r[6] * ox + r[7] * oy + r[8] * oz)  # fmt: skip
    return pos, axes, e


def _best(kernel: Kernel, q: list[float], j: int, a: Vec3, p: Vec3, e: Vec3, target: Vec3,
          w: float) -> tuple[float, float, float]:
    """Joint ``j``'s closed-form move towards ``target`` (as :func:`~robopose.solver.ccd._update`):
    sets ``q[j]`` and returns ``(1, cos δ, sin δ)`` for a turn by ``δ``, ``(0, d, 0)`` for a
    slide by ``d`` [m]."""
    ax, ay, az = a
    ex, ey, ez = e
    tx, ty, tz = target
    old = q[j]
    lower, upper = kernel.lower[j], kernel.upper[j]
    if kernel.kind[j] == REVOLUTE:
        px, py, pz = p
        rx, ry, rz = ex - px, ey - py, ez - pz
        sx, sy, sz = tx - px, ty - py, tz - pz
        # 0.0 + as the general sums start, so a signed zero cannot change atan2's quadrant
        ss = 0.0 + w * (ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx))
        along = (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
        cc = 0.0 + w * (rx * sx + ry * sy + rz * sz - along)
        if cc == 0.0 and ss == 0.0:
            new = old
        else:
            new = old + math.atan2(ss, cc)
            if not lower <= new <= upper:
                new = best_angle(old, cc, ss, lower, upper)
        q[j] = new
        delta = new - old
        return 1.0, math.cos(delta), math.sin(delta)
    num = 0.0 + w * (ax * (tx - ex) + ay * (ty - ey) + az * (tz - ez))
    den = 0.0 + w
    if den <= 0.0:
        return 0.0, 0.0, 0.0
    new = min(max(old + num / den, lower), upper)
    q[j] = new
    return 0.0, new - old, 0.0


def sweep_root_first_point(kernel: Kernel, problem: Problem, q: list[float]) -> list[Vec3]:
    """:func:`~robopose.solver.ccd.sweep_root_first` for one point target."""
    return [root_first_frames(kernel, problem, q)[0]]


def root_first_frames(kernel: Kernel, problem: Problem,
                      q: list[float]) -> tuple[Vec3, list[Vec3], list[Vec3]]:
    """:func:`sweep_root_first_point`'s sweep, returning the effector's position [m] and the
    joints' origins [m] and axes as the sweep carried them along (every active joint's is current)."""
    pos, axes, e = _start(kernel, problem, q)
    target, w = problem.points[0], problem.weights[0]
    for j, below in zip(problem.active, problem.below):
        p, a = pos[j], axes[j]
        turns, c, s = _best(kernel, q, j, a, p, e, target, w)
        if not turns:
            dx, dy, dz = a[0] * c, a[1] * c, a[2] * c
            e = (e[0] + dx, e[1] + dy, e[2] + dz)
            pos[j] = (p[0] + dx, p[1] + dy, p[2] + dz)  # a slide moves its own frame (for the polish)
            for i in below:
                x, y, z = pos[i]
                pos[i] = (x + dx, y + dy, z + dz)
            continue
        if c == 1.0 and s == 0.0:
            continue
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = rotation_about(a, c, s)
        px, py, pz = p
        x, y, z = e[0] - px, e[1] - py, e[2] - pz
        e = (px + r0 * x + r1 * y + r2 * z, py + r3 * x + r4 * y + r5 * z, pz + r6 * x + r7 * y + r8 * z)
        seen = turned = None
        for i in below:
            x, y, z = pos[i]
            x, y, z = x - px, y - py, z - pz
            pos[i] = (px + r0 * x + r1 * y + r2 * z, py + r3 * x + r4 * y + r5 * z,
                      pz + r6 * x + r7 * y + r8 * z)  # fmt: skip
            axis = axes[i]
            if axis != seen:  # parallel joints share their axis: turned once (equal, signed zeros aside)
                seen = axis
                x, y, z = axis
                # 0.0 + as the general sweep's turn about the origin: never a negative zero, so
                # axes that differ only in their zeros' signs turn to the very same tuple
                turned = (0.0 + r0 * x + r1 * y + r2 * z, 0.0 + r3 * x + r4 * y + r5 * z,
                          0.0 + r6 * x + r7 * y + r8 * z)  # fmt: skip
            axes[i] = turned
    kernel.complete(q)
    return e, pos, axes


#: Relative size below which a joint's first-order pull is taken as none (rounding).
STILL = 1e-9


def settled(kernel: Kernel, problem: Problem, e: Vec3, pos: list[Vec3], axes: list[Vec3]) -> bool:
    """True when no joint can move towards the target from here: each revolute joint is at the
    minimum of its own turn (``S`` ≈ 0 with ``C`` > 0 in the terms of :mod:`~robopose.solver.ccd`)
    and each slide at the minimum of its own slide, inside its limits.

    ``S`` is also the joint's entry of the gradient ``Jᵀ r``, so the error is stationary: neither
    another sweep nor a Gauss–Newton step moves (the straight-arm saddle a root-first sweep
    leaves a SCARA arm on). ``e``, ``pos`` and ``axes`` are from :func:`root_first_frames`.
    """
    target = problem.points[0]
    for j, turns in zip(problem.active, problem.revolute):
        if not still(axes[j], pos[j], e, target, turns, kernel.reach):
            return False
    return True


def still(a: Vec3, p: Vec3, e: Vec3, t: Vec3, turns: bool, reach: float) -> bool:
    """True when a joint of unit axis ``a`` through ``p`` [m] (turning, or sliding when not
    ``turns``) has no pull on the effector at ``e`` towards ``t`` [m]: :func:`settled` for one
    joint (``reach`` [m] scales a slide's). Scalars only, so the compiled sweeps compile it."""
    ax, ay, az = a
    ex, ey, ez = e
    tx, ty, tz = t
    if turns:
        px, py, pz = p
        rx, ry, rz = ex - px, ey - py, ez - pz
        sx, sy, sz = tx - px, ty - py, tz - pz
        ss = ax * (ry * sz - rz * sy) + ay * (rz * sx - rx * sz) + az * (rx * sy - ry * sx)
        cc = rx * sx + ry * sy + rz * sz - (ax * rx + ay * ry + az * rz) * (ax * sx + ay * sy + az * sz)
        return abs(ss) <= STILL * cc or (ss == 0.0 and cc == 0.0)
    return abs(ax * (tx - ex) + ay * (ty - ey) + az * (tz - ez)) <= STILL * reach


def root_first_sweeps(kernel: Kernel, problem: Problem, q: list[float], tol: float, budget: int,
                      stall: float):
    """Up to ``budget`` ≥ 1 root-first sweeps on ``q`` (in place), as
    :func:`~robopose.solver.ik.solve` runs CCD: until within ``tol`` [m] or a sweep gains less
    than the fraction ``stall``, and no further when the first leaves the arm :func:`settled`.

    Returns ``(sweeps, settled, frames, measured)``: ``frames`` is ``(None, origins, axes)`` as the
    last sweep carried them and ``measured`` ``(positions, cost, worst)`` after it, what
    :func:`~robopose.solver.polish_point.polish_point` takes in place of a forward pass.
    """
    cost = math.inf
    sweeps = 0
    while True:
        e, pos, axes = root_first_frames(kernel, problem, q)
        sweeps += 1
        new, worst = problem.measure([e])
        if worst <= tol:
            break
        if sweeps == 1 and settled(kernel, problem, e, pos, axes):
            return sweeps, True, (None, pos, axes), ([e], new, worst)
        if sweeps >= budget or new > cost * (1.0 - stall):
            break
        cost = new
    return sweeps, False, (None, pos, axes), ([e], new, worst)


def sweep_tip_first_point(kernel: Kernel, problem: Problem, q: list[float]) -> list[Vec3]:
    """:func:`~robopose.solver.ccd.sweep_tip_first` for one point target."""
    pos, axes, e = _start(kernel, problem, q)
    target, w = problem.points[0], problem.weights[0]
    for j in reversed(problem.active):
        p, a = pos[j], axes[j]
        turns, c, s = _best(kernel, q, j, a, p, e, target, w)
        if not turns:
            e = (e[0] + a[0] * c, e[1] + a[1] * c, e[2] + a[2] * c)
        elif c != 1.0 or s != 0.0:
            r0, r1, r2, r3, r4, r5, r6, r7, r8 = rotation_about(a, c, s)
            px, py, pz = p
            x, y, z = e[0] - px, e[1] - py, e[2] - pz
            e = (px + r0 * x + r1 * y + r2 * z, py + r3 * x + r4 * y + r5 * z, pz + r6 * x + r7 * y + r8 * z)
    kernel.complete(q)
    return [e]
