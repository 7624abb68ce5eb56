"""The public solver: :func:`solve` (robust, to convergence) and :func:`step` (one CCD sweep)."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping, Sequence
from enum import Enum
from typing import NamedTuple

from robopose.model import JointTree, Pose
from robopose.solver.avoid import CollisionAvoidance
from robopose.solver.ccd import sweep_root_first, sweep_tip_first
from robopose.solver.kernel import REVOLUTE, Kernel, Vec3, kernel_for
from robopose.solver.polish import polish
from robopose.solver.problem import Problem

ArrayLike3 = Sequence[float]

#: Default tolerance as a fraction of the tree's reach (``JointTree.reach``).
DEFAULT_RELATIVE_TOL = 1e-5
#: Start errors below this fraction of the reach count as a drag: polish without CCD first.
WARM_RADIUS = 0.05
#: Attempts ending on the best error found so far again that make solve stop looking.
REPEATS_TO_GIVE_UP = 6
#: Relative difference of squared errors below which two attempts found "the same" pose.
SAME_ERROR = 1e-2


class Ordering(Enum):
    """The order in which a CCD sweep visits the joints."""

    TIP_FIRST = "tip-first"
    """Deepest joint first, the classic CCD order."""
    ROOT_FIRST = "root-first"
    """Root first: large joints move first and the wrist corrects last."""
    ALTERNATE = "alternate"
    """Root first, and tip first on the next attempt: each escapes starts where the other stalls."""


class IKResult(NamedTuple):
    """The outcome of :func:`solve` or :func:`step`.

    ``errors`` is the distance [m] of each targeted effector from its target; ``converged`` is
    True when every positively weighted target is within the tolerance. ``total_error`` is the
    weighted sum of squared distances [m²], ``restarts`` the number of attempts after the first
    (from the start pose in another way, then from random poses). ``clearance`` is the pose's
    least distance between counted pairs [m] when collisions were avoided, else ``None``; a
    pose closer than the margin is never ``converged``.
    """

    pose: Pose
    errors: dict[str, float]
    iterations: int
    converged: bool
    total_error: float
    restarts: int = 0
    clearance: float | None = None


def _sweep(ordering: Ordering, attempt: int = 0) -> Callable[[Kernel, Problem, list[float]], list[Vec3]]:
    if ordering is Ordering.TIP_FIRST or (ordering is Ordering.ALTERNATE and attempt % 2):
        return sweep_tip_first
    return sweep_root_first


def _result(
    tree: JointTree,
    problem: Problem,
    q: list[float],
    e: list[Vec3],
    tol: float,
    iterations: int,
    restarts: int,
    avoid: CollisionAvoidance | None = None,
) -> IKResult:
    """The result for joint values ``q`` with effector positions ``e`` [m]."""
    errors = {}
    for name, (x, y, z), (tx, ty, tz) in zip(problem.names, e, problem.points):
        errors[name] = math.sqrt((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
    cost, worst = problem.measure(e)
    clearance = None if avoid is None else avoid.clearance(q)
    converged = worst <= tol and (clearance is None or clearance > avoid.margin)
    return IKResult(Pose(tree.names, q, tree=tree), errors, iterations, converged, cost, restarts, clearance)


def _prepare(
    tree: JointTree, start_pose: Pose, targets: Mapping[str, ArrayLike3], weights: Mapping[str, float] | None
) -> tuple[Kernel, Problem, list[float]]:
    """The tree's kernel, the problem, and the start pose clipped into the limits as a complete list."""
    kernel = kernel_for(tree)
    values: list[float] = tree.check_pose(start_pose).tolist()
    q = [min(max(v, lo), hi) for v, lo, hi in zip(values, kernel.lower, kernel.upper)]
    return kernel, Problem(tree, kernel, targets, weights), kernel.complete(q)


def step(
    tree: JointTree,
    pose: Pose,
    targets: Mapping[str, ArrayLike3],
    *,
    weights: Mapping[str, float] | None = None,
    ordering: Ordering = Ordering.ROOT_FIRST,
    tol: float | None = None,
) -> IKResult:
    """Exactly one CCD sweep from ``pose`` towards ``targets`` (effector name → xyz [m]).

    The total weighted squared error never increases and the result is inside the limits
    (``pose`` is clipped into them first). ``tol`` [m] only decides ``converged``.
    """
    kernel, problem, q = _prepare(tree, pose, targets, weights)
    tol = DEFAULT_RELATIVE_TOL * tree.reach if tol is None else float(tol)
    _sweep(ordering)(kernel, problem, q)
    rots, pos, _ = kernel.frames(q)
    return _result(tree, problem, q, problem.positions(kernel, rots, pos), tol, 1, 0)


def _ccd(kernel: Kernel, problem: Problem, q: list[float], sweep, tol: float, budget: int, stall: float):
    """CCD sweeps until within ``tol``, ``budget`` sweeps, or a sweep gains less than ``stall``.

    Returns the number of sweeps and the effector positions [m] after the last one.
    """
    cost = math.inf
    sweeps = 0
    e = None
    while sweeps < budget:
        e = sweep(kernel, problem, q)
        sweeps += 1
        new, worst = problem.measure(e)
        if worst <= tol or new > cost * (1.0 - stall):
            break
        cost = new
    return sweeps, e


def solve(
    tree: JointTree,
    start_pose: Pose,
    targets: Mapping[str, ArrayLike3],
    *,
    tol: float | None = None,
    weights: Mapping[str, float] | None = None,
    max_iterations: int = 100,
    ordering: Ordering = Ordering.ALTERNATE,
    polish_steps: int | None = 30,
    ccd_sweeps: int = 2,
    restarts: int = 30,
    warm_radius: float = WARM_RADIUS,
    seed: int = 0,
    avoid_collisions: CollisionAvoidance | None = None,
) -> IKResult:
    """Move the effectors of ``tree`` to ``targets`` (effector name → xyz [m]) from ``start_pose``.

    Each attempt runs up to ``ccd_sweeps`` CCD sweeps in ``ordering`` (stopping early when a
    sweep stalls), then up to ``polish_steps`` damped Gauss–Newton steps with the limits
    enforced. When every target is within ``warm_radius × tree.reach`` of the start (a drag in
    the editor) the first attempt polishes straight away. An attempt that ends short of ``tol``
    [m] (default ``1e-5 × tree.reach``) is followed by one from the start with CCD sweeps (in
    the other order for :attr:`Ordering.ALTERNATE`) and then by up to ``restarts`` attempts:
    in turn from a random pose with the root joint half a turn from the best pose so far, from
    the best pose with every joint moved at random, and from a random in-limit pose (seeded by
    ``seed``, so a call is deterministic); the best pose found is returned. ``max_iterations``
    caps the sweeps plus steps of each attempt.

    With ``polish_steps=None`` and ``restarts=0`` this is plain CCD: sweeps until converged, a
    fixed point, or ``max_iterations``. Joint limits always hold in the result.

    With ``avoid_collisions`` (a :class:`~robopose.solver.avoid.CollisionAvoidance`) the result
    keeps its clearance margin where it can: the polish rejects steps that would break it, an
    attempt counts as converged only with it kept, and a pose that keeps it beats any that does
    not when choosing between attempts. A target reachable only in contact comes back with
    ``converged=False`` and the pose's ``clearance``. Unknown effector
    names raise :class:`~robopose.errors.UnknownNameError`, a pose of another tree
    :class:`~robopose.errors.ModelError`; an unreachable target is a normal result with
    ``converged=False`` and the closest pose found.
    """
    if max_iterations < 1 or restarts < 0 or ccd_sweeps < 0:
        raise ValueError("max_iterations must be ≥ 1, restarts and ccd_sweeps ≥ 0")
    kernel, problem, start = _prepare(tree, start_pose, targets, weights)
    tol = DEFAULT_RELATIVE_TOL * tree.reach if tol is None else float(tol)
    frames = kernel.frames(start)
    e = problem.positions(kernel, frames[0], frames[1])
    _, worst = problem.measure(e)
    avoid = avoid_collisions
    feasible = None if avoid is None else avoid.clear
    if worst <= tol and (avoid is None or avoid.clear(start)):
        return _result(tree, problem, start, e, tol, 0, 0, avoid)
    warm = polish_steps is not None and worst <= warm_radius * tree.reach
    flip = _flip_joint(kernel, problem)
    plan = _plan(kernel, problem, ordering, warm, restarts, flip is not None)
    rng: random.Random | None = None
    best_q, best_cost, best_e, iterations, repeats = start, math.inf, e, 0, 0
    best_ok = False  # whether the best pose keeps the clearance (always, without avoidance)
    tried = 0
    for seed_from, number in plan:
        tried += 1
        if seed_from is _Seed.START:
            q = list(start)
        else:
            rng = rng or random.Random(seed)
            q = _random_pose(kernel, rng)
            if seed_from is _Seed.TURNED and flip is not None:
                q[flip] = _half_turn(kernel, flip, best_q[flip])
            elif seed_from is _Seed.NEAR_BEST:
                q = _near(kernel, best_q, rng)
            kernel.complete(q)
        used = 0
        if polish_steps is None:
            used, e = _ccd(kernel, problem, q, _sweep(ordering, number), tol, max_iterations, 1e-12)
            cost, worst = problem.measure(e)
        else:
            if number >= 0:
                budget = min(ccd_sweeps, max_iterations)
                used, _ = _ccd(kernel, problem, q, _sweep(ordering, number), tol, budget, 0.05)
            budget = min(polish_steps, max_iterations - used)
            known = frames if number < 0 and seed_from is _Seed.START else None
            cost, worst, steps, e = polish(kernel, problem, q, tol, budget, known, feasible)
            used += steps
        iterations += used
        ok = feasible is None or feasible(q)
        if worst <= tol and ok:
            best_q, best_e = q, e
            break
        # A pose that keeps the clearance beats any that does not, whatever their errors.
        if (ok and not best_ok) or (ok == best_ok and cost < best_cost * (1.0 - SAME_ERROR)):
            best_q, best_cost, best_e, best_ok, repeats = q, cost, e, ok, 0
        elif (ok == best_ok and seed_from is not _Seed.NEAR_BEST
              and cost <= best_cost * (1.0 + SAME_ERROR)):
            # The same closest pose again: most likely the target is out of reach. Attempts near
            # the best pose do not count, since they often fall back into it when it is not.
            repeats += 1
            if repeats >= REPEATS_TO_GIVE_UP:
                break
    return _result(tree, problem, best_q, best_e, tol, iterations, tried - 1, avoid)


class _Seed(Enum):
    """Where an attempt of :func:`solve` starts."""

    START = "start"
    """The caller's start pose."""
    RANDOM = "random"
    """A uniformly random in-limit pose."""
    TURNED = "turned"
    """A random pose whose root joint is half a turn from where the best attempt left it."""
    NEAR_BEST = "near best"
    """The best pose so far with every joint moved by a random fraction of its range."""


#: The kinds of restart, in turn. Measured on the two-effector OpenMANIPULATOR-X (docs/solver.md):
#: this order solved all of 1,800 targets; half-turned and near-best alone did too but, rarely
#: ending on the same closest pose twice, took 50 % longer to give up on an unreachable target.
RESTART_CYCLE = (_Seed.TURNED, _Seed.NEAR_BEST, _Seed.RANDOM)


def _plan(kernel: Kernel, problem: Problem, ordering: Ordering, warm: bool, restarts: int, turn: bool):
    """The attempts of :func:`solve`: ``(where it starts, number)``; number −1 only polishes.

    The number picks the sweep order (see :func:`_sweep`). Restarts cycle through
    :data:`RESTART_CYCLE`; the half-turned and near-best ones only polish, since a CCD sweep
    would turn the root back to face the targets, into the basin earlier attempts fell into.
    Without ``turn`` (no joint to turn) a random start takes the half-turned one's place. Made
    lazily, so the common case of a first attempt that converges pays for nothing else.
    """
    if warm:
        yield _Seed.START, -1
    yield _Seed.START, 0
    if ordering is Ordering.ALTERNATE:
        yield _Seed.START, 1
    if problem.unreachable(kernel):
        return
    cycle = RESTART_CYCLE if turn else tuple(_Seed.RANDOM if s is _Seed.TURNED else s for s in RESTART_CYCLE)
    for n in range(2, 2 + restarts):
        kind = cycle[(n - 2) % len(cycle)]
        yield kind, n if kind is _Seed.RANDOM else -1


def _flip_joint(kernel: Kernel, problem: Problem) -> int | None:
    """The first active revolute joint with room to turn half a turn, if there is one."""
    for j in problem.active:
        if kernel.kind[j] == REVOLUTE and kernel.upper[j] - kernel.lower[j] >= math.pi:
            return j
    return None


def _half_turn(kernel: Kernel, j: int, value: float) -> float:
    """``value`` [rad] turned by π, whichever way stays inside joint ``j``'s limits."""
    lo, hi = kernel.lower[j], kernel.upper[j]
    turned = value + math.pi if value + math.pi <= hi else value - math.pi
    return min(max(turned, lo), hi)


def _random_pose(kernel: Kernel, rng: random.Random) -> list[float]:
    """A uniformly random in-limit pose; continuous joints draw from one turn."""
    q = []
    for lo, hi in zip(kernel.lower, kernel.upper):
        lo2, hi2 = max(lo, -math.pi), min(hi, math.pi)
        if lo2 > hi2:  # a range entirely beyond ±π
            lo2, hi2 = lo, min(hi, lo + 2 * math.pi)
        q.append(rng.uniform(lo2, hi2) if hi2 > lo2 else lo2)
    return q


#: Standard deviation of a :attr:`_Seed.NEAR_BEST` move, as a fraction of the joint's range.
NEAR_SPREAD = 0.3


def _near(kernel: Kernel, best: list[float], rng: random.Random) -> list[float]:
    """``best`` with each joint moved by a normal step of ``NEAR_SPREAD`` × its range, clipped."""
    q = []
    for v, lo, hi in zip(best, kernel.lower, kernel.upper):
        span = min(hi, v + math.pi) - max(lo, v - math.pi)
        q.append(min(max(v + rng.gauss(0.0, NEAR_SPREAD * span), lo), hi))
    return q
