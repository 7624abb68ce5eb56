"""The CCD update of a leader whose followers carry targets: the joints move together.

Turning leader ``j`` by ``δ`` turns each follower ``f`` by ``m_f δ`` (``m_f`` its multiplier), so a
target carried by several of these joints moves by a composition of rotations. Two cases have an
exact closed form, as the plain CCD update does:

- **Prismatic** (a follower is of its leader's kind): target ``k`` slides by ``g_k δ`` with
  ``g_k = Σ m a`` over the joints of the group that carry it, so the error is quadratic in ``δ``,
  least at ``δ* = Σ w g_k·(t − e_k) / Σ w |g_k|²``, clamped into the limits (exact for a convex
  quadratic).
- **Revolute, one rate**: when the joints carrying each target share one axis line (same world
  axis, pivots on it), the target turns about that line by ``M_k δ`` (``M_k`` the sum of their
  multipliers, signed by the axis direction). When every moved target has the same ``|M_k| = μ``
  the error is one sinusoid of ``μ δ``, minimised by the plain update's ``atan2`` in ``μ δ``.
  This covers a follower on its leader's axis and fingers mirrored by a multiplier of −1.

Otherwise the update is a one-dimensional Gauss–Newton step along the group's combined motion
(``g_k = Σ m a × (e_k − p)``), halved until the weighted error falls, and no move when it never
does. Every case leaves the error no higher than before, so a sweep still never raises it.
A revolute group that turns orientation terms always takes the fallback, its step including the
terms' motion (``Σ m a × v``).
"""

from __future__ import annotations

from robopose.solver.angle import best_angle
from robopose.solver.kernel import PRISMATIC, Kernel, Vec3
from robopose.solver.problem import Problem

#: Two unit axes or a pivot offset [m] closer than this count as the same line.
SAME_LINE = 1e-9
#: Halvings of the fallback step before the update gives up and leaves the joint where it is.
HALVINGS = 30


def _cross(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _carriers(problem: Problem, n: int) -> dict[int, list[tuple[int, float]]]:
    """For each target the ``n``-th active joint moves: ``(joint, multiplier)`` of the group carrying it."""
    out: dict[int, list[tuple[int, float]]] = {}
    for joint, m, mine in problem.members[n]:
        for k in mine:
            out.setdefault(k, []).append((joint, m))
    return out


def _prismatic(problem: Problem, carriers, axes: list[Vec3], e: list[Vec3]) -> float | None:
    """The exact best slide ``δ`` [m] of the leader, or None when no target moves."""
    num = den = 0.0
    for k, group in carriers.items():
        gx = gy = gz = 0.0
        for joint, m in group:
            ax, ay, az = axes[joint]
            gx, gy, gz = gx + m * ax, gy + m * ay, gz + m * az
        w = problem.weights[k]
        tx, ty, tz = problem.points[k]
        ex, ey, ez = e[k]
        num += w * (gx * (tx - ex) + gy * (ty - ey) + gz * (tz - ez))
        den += w * (gx * gx + gy * gy + gz * gz)
    return num / den if den > 0.0 else None


def _one_rate(problem: Problem, carriers, pos: list[Vec3], axes: list[Vec3], e: list[Vec3]):
    """``(μ, C, S)`` when every moved target turns about one line at the rate ``±μ``; else None.

    The weighted error after the leader turns by ``δ`` is then ``const − 2 (C cos μδ + S sin μδ)``.
    """
    rate = None
    cc = ss = 0.0
    for k, group in carriers.items():
        first = group[0][0]
        a, p = axes[first], pos[first]
        total = 0.0
        for joint, m in group:
            b = axes[joint]
            if max(map(abs, _cross(a, b))) > SAME_LINE:
                return None
            off = (pos[joint][0] - p[0], pos[joint][1] - p[1], pos[joint][2] - p[2])
            if max(map(abs, _cross(off, a))) > SAME_LINE:
                return None
            total += m if _dot(a, b) > 0.0 else -m
        if total == 0.0:  # the turns cancel: this target does not move
            continue
        if rate is None:
            rate = abs(total)
        elif abs(abs(total) - rate) > 1e-12 * rate:
            return None
        sign = 1.0 if total > 0.0 else -1.0
        w = problem.weights[k]
        ex, ey, ez = e[k]
        tx, ty, tz = problem.points[k]
        r = (ex - p[0], ey - p[1], ez - p[2])
        s = (tx - p[0], ty - p[1], tz - p[2])
        ss += sign * w * _dot(a, _cross(r, s))
        cc += w * (_dot(r, s) - _dot(a, r) * _dot(a, s))
    return (0.0, 0.0, 0.0) if rate is None else (rate, cc, ss)


def _gauss_newton(problem: Problem, carriers, pos: list[Vec3], axes: list[Vec3], e: list[Vec3]) -> float:
    """The one-dimensional Gauss–Newton turn ``δ`` [rad] along the group's combined motion."""
    num = den = 0.0
    for k, group in carriers.items():
        gx = gy = gz = 0.0
        ex, ey, ez = e[k]
        for joint, m in group:
            ax, ay, az = axes[joint]
            px, py, pz = pos[joint]
            vx, vy, vz = ex - px, ey - py, ez - pz
            gx += m * (ay * vz - az * vy)
            gy += m * (az * vx - ax * vz)
            gz += m * (ax * vy - ay * vx)
        w = problem.weights[k]
        tx, ty, tz = problem.points[k]
        num += w * (gx * (tx - ex) + gy * (ty - ey) + gz * (tz - ez))
        den += w * (gx * gx + gy * gy + gz * gz)
        for i in problem.target_terms[k]:  # a term's vector v turns at Σ m a × v
            vx, vy, vz = e[i]
            gx = gy = gz = 0.0
            for joint, m in group:
                ax, ay, az = axes[joint]
                gx += m * (ay * vz - az * vy)
                gy += m * (az * vx - ax * vz)
                gz += m * (ax * vy - ay * vx)
            w = problem.weights[i]
            tx, ty, tz = problem.points[i]
            num += w * (gx * (tx - vx) + gy * (ty - vy) + gz * (tz - vz))
            den += w * (gx * gx + gy * gy + gz * gz)
    return num / den if den > 0.0 else 0.0


def coupled_update(kernel: Kernel, problem: Problem, q: list[float], n: int, frames) -> None:
    """Move the ``n``-th active joint, a leader with followers that carry targets, in place on ``q``.

    ``frames`` is :meth:`Kernel.frames` of ``q`` (which is complete); ``q`` is left complete.
    """
    j = problem.active[n]
    rots, pos, axes = frames
    e = problem.positions(kernel, rots, pos)
    carriers = _carriers(problem, n)
    old, lo, hi = q[j], kernel.lower[j], kernel.upper[j]
    if kernel.kind[j] == PRISMATIC:
        d = _prismatic(problem, carriers, axes, e)
        if d is not None:
            q[j] = min(max(old + d, lo), hi)
            kernel.complete(q)
        return
    exact = None if problem.turns[n] else _one_rate(problem, carriers, pos, axes, e)
    if exact is not None:
        rate, cc, ss = exact
        if rate > 0.0:
            turn = best_angle(0.0, cc, ss, rate * (lo - old), rate * (hi - old))
            q[j] = min(max(old + turn / rate, lo), hi)
            kernel.complete(q)
        return
    step = _gauss_newton(problem, carriers, pos, axes, e)
    cost = problem.cost(e)
    for _ in range(HALVINGS):
        if step == 0.0:
            return
        q[j] = min(max(old + step, lo), hi)
        kernel.complete(q)
        trial = kernel.frames(q)
        if problem.cost(problem.positions(kernel, trial[0], trial[1])) < cost:
            return
        step *= 0.5
    q[j] = old
    kernel.complete(q)
