"""Damped least squares (Levenberg–Marquardt) with joint limits, to finish what CCD starts.

CCD gets near a solution in a few sweeps but then creeps (linear convergence, slower the longer
the chain). A Gauss–Newton step converges quadratically near a zero-residual solution. Each step
solves ``min |√w (t − e) − J̃ dq|² + λ |dq|²`` over the free joints, in whichever of joint space
or task space is smaller. Limits are handled by an active set: a joint already on a bound whose
step points outwards is frozen and the step recomputed, and the rest is clamped.

Mimic joints: the unknowns are the independent joints only. A leader's column is the chain rule
``J·M``: its own column plus each follower's column times the follower's multiplier, so the
step is exact Gauss–Newton over the joints that are free; every trial pose is completed before
its forward kinematics. A leader with followers never wraps by a whole turn (its followers
would turn by the multiple of it).

Orientation terms (:mod:`robopose.solver.orientation`) minimise the same cost as the sweeps. A
direction's rows are its term's: residual ``√w (d − v)``, a revolute joint's column ``√w a × v``
(no lever arm; a slide turns nothing). A whole orientation's three terms would take nine rows;
since its vectors ``v_i`` are orthonormal, ``Σ_i (a × v_i)·(b × v_i) = 2 a·b`` and
``Σ_i (a × v_i)·(d_i − v_i) = a·Σ_i v_i × d_i``, so three rows, residual ``√(w/2) Σ_i v_i × d_i`` and
column ``√(2w) a``, give the same normal equations and so the same step.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from operator import mul

from robopose.solver.damped import DampedSystem
from robopose.solver.kernel import REVOLUTE, Kernel
from robopose.solver.problem import Problem

#: A step whose linear model gains less than this fraction of the error ends the polish.
STATIONARY = 1e-8
TAU = 2.0 * math.pi
SQRT2 = math.sqrt(2.0)
SQRT_HALF = math.sqrt(0.5)
#: Damping of the first step, relative to the mean squared Jacobian column.
INITIAL_DAMPING = 1e-4


def _drop_still_rows(r: list[float], cols: list[list[float]]):
    """Residual rows no joint moves (the normal of a planar arm): they cannot change the step."""
    keep = [i for i, row in enumerate(zip(*cols)) if any(row)]
    if len(keep) == len(r):
        return r, cols
    return [r[i] for i in keep], [[c[i] for i in keep] for c in cols]


def wraps(kind: int, v: float, lower: float, upper: float) -> bool:
    """True when revolute ``v`` [rad], past a bound, is a whole turn from a value inside the limits.

    A servo's range is often a little under a turn: the way past one bound then ends just inside
    the other, which the pose takes instead of stopping on the bound.
    """
    if kind != REVOLUTE:
        return False
    shifted = v + TAU if v < lower else v - TAU
    return lower <= shifted <= upper


def pinned_columns(free: Sequence[int], dq: Sequence[float], q: Sequence[float],
                   active: Sequence[int], lower: Sequence[float], upper: Sequence[float],
                   wrap_kind: Sequence[int]) -> list[int]:
    """The columns of ``free`` whose step ``dq`` would push their joint (``active[f]``) on
    past the limit it sits on, and not round to the other side of a full turn."""
    out = []
    for f, d in zip(free, dq):
        j = active[f]
        if ((d < 0.0 and q[j] <= lower[j]) or (d > 0.0 and q[j] >= upper[j])) \
                and not wraps(wrap_kind[j], q[j] + d, lower[j], upper[j]):
            out.append(f)
    return out


def held_step(solve: Callable[[list[int], float], list[float] | None], lam: float, free: list[int],
              bound: bool, q: Sequence[float], active: Sequence[int], lower: Sequence[float],
              upper: Sequence[float], wrap_kind: Sequence[int]) -> tuple[list[int], list[float] | None]:
    """The active set of one damped step: ``solve(free, lam)`` for the columns ``free`` at damping
    ``lam``, then again without those it pushes on past the limit they sit on
    (:func:`pinned_columns`) until none does. Returns the columns left free and their step;
    ``None`` for a singular system or when the limits hold every column (more damping turns the
    step towards the gradient). With no joint on a limit (``bound`` false) the first step stands."""
    while True:
        dq = solve(free, lam)
        if dq is None or not bound:
            return free, dq
        pinned = pinned_columns(free, dq, q, active, lower, upper, wrap_kind)
        if not pinned:
            return free, dq
        free = [f for f in free if f not in pinned]
        if not free:
            return free, None


def stepped(q: Sequence[float], free: Sequence[int], dq: Sequence[float],
            active: Sequence[int], lower: Sequence[float], upper: Sequence[float],
            wrap_kind: Sequence[int]) -> list[float]:
    """``q`` with each free column's joint moved by its step, stopped at its limits, or taken
    round a whole turn where that lands inside them."""
    trial = list(q)
    for f, d in zip(free, dq):
        j = active[f]
        v = q[j] + d
        if v < lower[j]:
            v = v + TAU if wraps(wrap_kind[j], v, lower[j], upper[j]) else lower[j]
        elif v > upper[j]:
            v = v - TAU if wraps(wrap_kind[j], v, lower[j], upper[j]) else upper[j]
        trial[j] = v
    return trial


def _kept_step(systems: dict[tuple[int, ...], DampedSystem], cols: list[list[float]], r: list[float],
               bound: bool, free: list[int], lam: float) -> list[float] | None:
    """The damped step of the columns ``free`` at ``lam``, each set's system made once per
    polish step (``systems``): a retry with more damping reuses the normal matrix."""
    key = tuple(free)
    system = systems.get(key)
    if system is None:
        system = systems[key] = DampedSystem([cols[f] for f in free] if bound else cols, r)
    return system.step(lam)


def _linear_gain(r: list[float], cols: list[list[float]], free: list[int], dq: list[float]) -> float:
    """How much the linearised error ``|r − J dq|²`` falls below ``|r|²`` for the step ``dq``."""
    left = list(r)
    for f, d in zip(free, dq):
        for i, c in enumerate(cols[f]):
            left[i] -= c * d
    return sum(map(mul, r, r)) - sum(map(mul, left, left))


def _group_column(members, revolute: bool, axes, pos, e, roots, blocks: int, spins) -> list[float]:
    """The chain-rule column of a leader whose followers carry targets: each member's column
    (the leader's own and its followers') times its multiplier, summed. ``blocks`` counts the
    row blocks (targets, then frames), ``spins[k]`` lists ``(block, entry, full)`` for the frames of
    target ``k``."""
    col = [0.0] * (3 * blocks)
    for member, m, mine in members:
        ax, ay, az = axes[member]
        px, py, pz = pos[member]
        for k in mine:
            w = m * roots[k]
            if revolute:
                ex, ey, ez = e[k]
                vx, vy, vz = ex - px, ey - py, ez - pz
                col[3 * k] += w * (ay * vz - az * vy)
                col[3 * k + 1] += w * (az * vx - ax * vz)
                col[3 * k + 2] += w * (ax * vy - ay * vx)
                for b, i, full in spins[k] if spins else ():
                    if full:
                        wi = m * roots[i] * SQRT2
                        col[3 * b] += wi * ax
                        col[3 * b + 1] += wi * ay
                        col[3 * b + 2] += wi * az
                    else:
                        wi = m * roots[i]
                        vx, vy, vz = e[i]
                        col[3 * b] += wi * (ay * vz - az * vy)
                        col[3 * b + 1] += wi * (az * vx - ax * vz)
                        col[3 * b + 2] += wi * (ax * vy - ay * vx)
            else:
                col[3 * k] += w * ax
                col[3 * k + 1] += w * ay
                col[3 * k + 2] += w * az
    return col


def _frame_rows(problem: Problem, e) -> list[float]:
    """The residual rows of the frames: ``√w (d − v)`` for a direction, ``√(w/2) Σ v_i × d_i`` for
    an orientation (three rows with the same normal equations as its nine, see the module)."""
    r: list[float] = []
    points, roots = problem.points, problem.roots
    for _, entries, _ in problem.frames:
        if len(entries) == 1:
            i = entries[0]
            w = roots[i]
            vx, vy, vz = e[i]
            dx, dy, dz = points[i]
            r += (w * (dx - vx), w * (dy - vy), w * (dz - vz))
            continue
        sx = sy = sz = 0.0
        for i in entries:
            vx, vy, vz = e[i]
            dx, dy, dz = points[i]
            sx += vy * dz - vz * dy
            sy += vz * dx - vx * dz
            sz += vx * dy - vy * dx
        w = roots[entries[0]] * SQRT_HALF
        r += (w * sx, w * sy, w * sz)
    return r


def _spins(problem: Problem):
    """Per target, ``(block, entry, full)`` of its frames; per active joint, those it turns."""
    count = problem.count
    per_target: list[list[tuple[int, int, bool]]] = [[] for _ in range(count)]
    of_entry = {}
    for f, (k, entries, _) in enumerate(problem.frames):
        spin = (count + f, entries[0], len(entries) > 1)
        per_target[k].append(spin)
        for i in entries:
            of_entry[i] = spin
    per_joint = [tuple(dict.fromkeys(of_entry[i] for i in turned)) for turned in problem.turns]
    return per_target, per_joint


def polish(kernel: Kernel, problem: Problem, q: list[float], tol: float, max_steps: int, frames=None,
           feasible=None, measured=None):
    """Damped Gauss–Newton steps on ``q`` (in place) until every target is within ``tol`` [m].

    ``frames`` may pass in :meth:`Kernel.frames` of ``q`` when the caller already has them, and
    with them ``measured``, ``(positions, cost, worst)`` of ``q``.
    ``feasible(q) -> bool`` is a constraint: from a feasible ``q``, a step that would leave it
    is rejected like one that raises the error (more damping, a shorter step).

    Returns ``(cost, worst, steps, positions)``: the weighted squared error [m²], the largest
    distance [m], the number of steps taken and the effector positions [m]. Stops early when
    the error stops falling (a local minimum, a limit or an unreachable target).
    """
    lower, upper, kind, wrap_kind = kernel.lower, kernel.upper, kernel.kind, kernel.wrap_kind
    active, reaches = problem.active, problem.reaches
    members, coupled = problem.members, problem.coupled
    has_followers = bool(kernel.mimic.followers)
    points, roots = problem.points, problem.roots
    count = problem.count
    blocks = count + len(problem.frames)
    spins, spun = _spins(problem) if problem.frames else ((), ())
    rots, pos, axes = frames or kernel.frames(q)
    if frames is not None and measured is not None:
        e, cost, worst = measured
    else:
        e = problem.positions(kernel, rots, pos)
        cost, worst = problem.measure(e)
    if not active:
        return cost, worst, 0, e
    mu = INITIAL_DAMPING
    moved = None
    steps = 0
    slow = 0
    if feasible is not None and not feasible(q):
        feasible = None  # nothing to keep from an infeasible start
    while worst > tol and steps < max_steps:
        steps += 1
        r: list[float] = []
        for k in range(count):
            w = roots[k]
            ex, ey, ez = e[k]
            tx, ty, tz = points[k]
            r += (w * (tx - ex), w * (ty - ey), w * (tz - ez))
        if spins:
            r += _frame_rows(problem, e)
        cols = []
        scale = 0.0
        for n, j in enumerate(active):
            if coupled[n]:
                col = _group_column(members[n], kind[j] == REVOLUTE, axes, pos, e, roots, blocks, spins)
                cols.append(col)
                scale += sum(map(mul, col, col))
                continue
            col = [0.0] * (3 * blocks)
            ax, ay, az = axes[j]
            if kind[j] == REVOLUTE:
                px, py, pz = pos[j]
                for k in reaches[n]:
                    w = roots[k]
                    ex, ey, ez = e[k]
                    vx, vy, vz = ex - px, ey - py, ez - pz
                    col[3 * k] = w * (ay * vz - az * vy)
                    col[3 * k + 1] = w * (az * vx - ax * vz)
                    col[3 * k + 2] = w * (ax * vy - ay * vx)
                if spins:
                    for b, i, full in spun[n]:
                        if full:  # the three axis terms' normal equations: rows √(2w) a
                            w = roots[i] * SQRT2
                            col[3 * b], col[3 * b + 1], col[3 * b + 2] = w * ax, w * ay, w * az
                        else:  # d(R v)/dδ = a × v for the direction's world vector v
                            w = roots[i]
                            vx, vy, vz = e[i]
                            col[3 * b] = w * (ay * vz - az * vy)
                            col[3 * b + 1] = w * (az * vx - ax * vz)
                            col[3 * b + 2] = w * (ax * vy - ay * vx)
            else:
                for k in reaches[n]:
                    w = roots[k]
                    col[3 * k], col[3 * k + 1], col[3 * k + 2] = w * ax, w * ay, w * az
            cols.append(col)
            scale += sum(map(mul, col, col))
        scale = scale / len(cols) or 1.0
        if len(r) > 3:
            r, cols = _drop_still_rows(r, cols)
        # some joint on a limit, which the active set may have to hold
        bound = any(q[j] <= lower[j] or q[j] >= upper[j] for j in active)
        accepted = stationary = rejected = False
        systems: dict[tuple[int, ...], DampedSystem] = {}  # this step's, per set of free joints
        solve = functools.partial(_kept_step, systems, cols, r, bound)
        while mu < 1e6 and not stationary:
            free, dq = held_step(solve, mu * scale, list(range(len(active))), bound, q, active, lower, upper,
                                 wrap_kind)
            if dq is None:
                mu *= 10.0
                continue
            trial = stepped(q, free, dq, active, lower, upper, wrap_kind)
            if has_followers:
                kernel.complete(trial)
            if rejected and mu <= 1e-2 and _linear_gain(r, cols, free, dq) <= STATIONARY * cost:
                # Even the linear model sees no way down: a saddle, a limit or the closest point.
                stationary = True
                break
            rots, pos2, axes2 = kernel.frames(trial)
            e2 = problem.positions(kernel, rots, pos2)
            cost2, worst2 = problem.measure(e2)
            if cost2 < cost and (feasible is None or feasible(trial)):
                slow = slow + 1 if cost2 > 0.5 * cost else 0
                q[:] = trial
                pos, axes, e, cost, worst = pos2, axes2, e2, cost2, worst2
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
    return cost, worst, steps, e
