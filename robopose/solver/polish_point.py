""":func:`~robopose.solver.polish.polish` for the commonest problem: one point target.

With one target and no orientation terms the residual has three rows, so every Jacobian column
is a 3-tuple and the damped system is one 3×3 solve by cofactors. This module takes the same
steps as the general polish (the same damping schedule, active set, whole-turn wrap and stops,
the same arithmetic in the same order) with the lists, the dispatch and the per-row loops of
the general case left out: about a third of a warm solve's time was spent there. It does not
handle a mimic group that carries the target or a clearance constraint; :func:`applies` says
when it may be used.
"""

from __future__ import annotations

import functools
import math

from robopose.solver.damped import damped_step3
from robopose.solver.kernel import Kernel, Vec3
from robopose.solver.polish import INITIAL_DAMPING, STATIONARY, held_step, stepped
from robopose.solver.problem import Problem


def applies(problem: Problem) -> bool:
    """True when :func:`polish_point` solves ``problem``'s polish: one target, a point, and no
    mimic group carrying it."""
    return problem.count == 1 and not problem.frames and not any(problem.coupled)


def polish_point(kernel: Kernel, problem: Problem, q: list[float], tol: float, max_steps: int, frames=None,
                 measured=None):
    """:func:`~robopose.solver.polish.polish` without a constraint, for a problem
    :func:`applies` to; the same arguments (but ``feasible``) and the same result:
    ``(cost [m²], worst [m], steps, positions [m])``."""
    lower, upper, wrap_kind = kernel.lower, kernel.upper, kernel.wrap_kind
    active, revolute = problem.active, problem.revolute
    has_followers = bool(kernel.mimic.followers)
    joint, (ox, oy, oz) = problem.anchors[0]
    tx, ty, tz = problem.points[0]
    weight = problem.weights[0]
    w = problem.roots[0]
    rots, pos, axes = frames or kernel.frames(q)
    if frames is not None and measured is not None:
        e, cost, worst = measured
        ex, ey, ez = e[0]
    else:
        r, t = rots[joint], pos[joint]
        ex = t[0] + r[0] * ox + r[1] * oy + r[2] * oz
        ey = t[1] + r[3] * ox + r[4] * oy + r[5] * oz
        ez = t[2] + r[6] * ox + r[7] * oy + r[8] * oz
        e = [(ex, ey, ez)]
        d2 = (ex - tx) ** 2 + (ey - ty) ** 2 + (ez - tz) ** 2
        cost, worst = weight * d2, math.sqrt(d2) if weight > 0.0 else 0.0
    if not active:
        return cost, worst, 0, e
    mu = INITIAL_DAMPING
    moved = None
    steps = 0
    slow = 0
    count = len(active)
    everything = list(range(count))
    while worst > tol and steps < max_steps:
        steps += 1
        rx, ry, rz = w * (tx - ex), w * (ty - ey), w * (tz - ez)
        cols: list[Vec3] = []
        scale = 0.0
        bound = False  # some joint on a limit, which the active set may have to hold
        for j, turns in zip(active, revolute):
            ax, ay, az = axes[j]
            if turns:
                px, py, pz = pos[j]
                vx, vy, vz = ex - px, ey - py, ez - pz
                cx, cy, cz = w * (ay * vz - az * vy), w * (az * vx - ax * vz), w * (ax * vy - ay * vx)
            else:
                cx, cy, cz = w * ax, w * ay, w * az
            cols.append((cx, cy, cz))
            scale += cx * cx + cy * cy + cz * cz
            v = q[j]
            if v <= lower[j] or v >= upper[j]:
                bound = True
        scale = scale / count or 1.0
        accepted = stationary = rejected = False
        solve = functools.partial(_point_step, cols, everything, (rx, ry, rz))
        while mu < 1e6 and not stationary:
            free, dq = held_step(solve, mu * scale, everything, bound, q, active, lower, upper, wrap_kind)
            if dq is None:
                mu *= 10.0
                continue
            trial = stepped(q, free, dq, active, lower, upper, wrap_kind)
            if has_followers:
                kernel.complete(trial)
            if rejected and mu <= 1e-2:
                lx, ly, lz = rx, ry, rz
                for f, d in zip(free, dq):
                    cx, cy, cz = cols[f]
                    lx -= cx * d
                    ly -= cy * d
                    lz -= cz * d
                if (rx * rx + ry * ry + rz * rz) - (lx * lx + ly * ly + lz * lz) <= STATIONARY * cost:
                    # Even the linear model sees no way down: a saddle, a limit or the closest point.
                    stationary = True
                    break
            rots, pos2, axes2 = kernel.frames(trial)
            r, t = rots[joint], pos2[joint]
            x = t[0] + r[0] * ox + r[1] * oy + r[2] * oz
            y = t[1] + r[3] * ox + r[4] * oy + r[5] * oz
            z = t[2] + r[6] * ox + r[7] * oy + r[8] * oz
            d2 = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
            cost2 = weight * d2
            if cost2 < cost:
                slow = slow + 1 if cost2 > 0.5 * cost else 0
                q[:] = trial
                pos, axes, ex, ey, ez, cost = pos2, axes2, x, y, z, cost2
                worst = math.sqrt(d2) if weight > 0.0 else 0.0
                moved = (rots, pos2, axes2)
                mu = max(mu * 0.1, 1e-9)
                accepted = True
                break
            rejected = True
            mu *= 10.0
        if not accepted or slow >= 4:
            break
    if moved is not None:  # the next solve often starts here (a drag, a path)
        kernel.remember(tuple(q), moved)
        e = [(ex, ey, ez)]
    return cost, worst, steps, e


def _point_step(cols: list[Vec3], everything: list[int], r: Vec3, free: list[int],
                lam: float) -> list[float] | None:
    """The damped step of the columns ``free`` at ``lam`` (all of ``cols`` when ``free`` is
    ``everything``)."""
    return damped_step3(cols if free is everything else [cols[f] for f in free], r, lam)
