"""The public solver: :func:`solve` (robust, to convergence) and :func:`step` (one CCD sweep)."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

from robopose.model import JointTree, Pose
from robopose.solver import backend
from robopose.solver.attempts import (
    Attempt,
    Seed,
    flip_joint,
    half_turn,
    idle_joints,
    near,
    plan,
    random_pose,
    sweep_orders,
)
from robopose.solver.avoid import CollisionAvoidance
from robopose.solver.ccd import sweep_root_first, sweep_tip_first
from robopose.solver.ccd_point import root_first_sweeps, sweep_root_first_point, sweep_tip_first_point
from robopose.solver.kernel import Kernel, Vec3, kernel_for
from robopose.solver.options import (
    CCD_STALL,
    CCD_STALL_ALONE,
    DEFAULT_OPTIONS,
    DEFAULT_RELATIVE_TOL,
    WARM_RADIUS,
    Ordering,
    SolveOptions,
)
from robopose.solver.polish import polish
from robopose.solver.polish_point import applies, polish_point
from robopose.solver.problem import Problem
from robopose.solver.target import Part, Target

__all__ = ["DEFAULT_RELATIVE_TOL", "WARM_RADIUS", "IKResult", "Ordering", "Part", "SolveOptions", "Target",
           "solve", "step"]

ArrayLike3 = Sequence[float]
#: What a target may be: a :class:`Target` or a plain point (3 numbers [m]).
TargetLike = Target | ArrayLike3
Sweep = Callable[[Kernel, Problem, list[float]], list[Vec3]]

#: Attempts ending on the best error found so far again that make solve stop looking.
REPEATS_TO_GIVE_UP = 6
#: Relative difference of squared errors below which two attempts found "the same" pose.
SAME_ERROR = 1e-2

_SWEEPS: dict[Ordering, Sweep] = {Ordering.ROOT_FIRST: sweep_root_first, Ordering.TIP_FIRST: sweep_tip_first}
_POINT_SWEEPS: dict[Ordering, Sweep] = {Ordering.ROOT_FIRST: sweep_root_first_point,
                                        Ordering.TIP_FIRST: sweep_tip_first_point}


class IKResult(NamedTuple):
    """The outcome of :func:`solve` or :func:`step`.

    ``errors`` is the distance [m] of each targeted effector from its target, ``angle_errors``
    the angle [rad] between each direction or orientation asked for and the effector's;
    ``converged`` is True when every positively weighted target is within the tolerances, and
    ``missed`` lists ``(effector, Part)`` for each part that is not (an arm that cannot reach a
    whole orientation gets the best weighted compromise, with ``Part.ORIENTATION`` and perhaps
    ``Part.POSITION`` here). ``total_error`` is the weighted sum of squared distances [m²], an
    angle ``φ`` counting as the arc ``2 sin(φ/2) × tree.reach``; ``restarts`` the number of
    attempts after the first (from the start pose in another way, then from random poses).
    ``clearance`` is the pose's least distance between counted pairs [m] when collisions were
    avoided, else ``None``; a pose closer than the margin is never ``converged``.
    """

    pose: Pose
    errors: dict[str, float]
    iterations: int
    converged: bool
    total_error: float
    restarts: int = 0
    clearance: float | None = None
    angle_errors: dict[str, float] = {}  # noqa: RUF012  # never mutated; every result makes its own
    missed: tuple[tuple[str, Part], ...] = ()


def _result(
    tree: JointTree,
    kernel: Kernel,
    problem: Problem,
    q: list[float],
    e: list[Vec3],
    tol: float,
    angle_tol: float,
    iterations: int,
    restarts: int,
    avoid: CollisionAvoidance | None = None,
    cost: float | None = None,
) -> IKResult:
    """The result for joint values ``q`` with entries ``e`` (:meth:`Problem.positions`);
    ``cost`` is their weighted error when the caller has it."""
    errors = {}
    missed: list[tuple[str, Part]] = []
    for name, (x, y, z), (tx, ty, tz), w in zip(problem.names, e, problem.points, problem.weights):
        errors[name] = d = math.sqrt((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
        if w > 0.0 and d > tol:
            missed.append((name, Part.POSITION))
    angle_errors = {}
    if problem.frames:
        for k, angle in problem.angles(e).items():
            name = problem.names[k]
            angle_errors[name] = angle
            if angle > angle_tol:
                missed.append((name, Part.ORIENTATION))
    if cost is None:
        cost = problem.cost(e)
    clearance = None if avoid is None else avoid.clearance(q)
    converged = not missed and (avoid is None or (clearance is not None and clearance > avoid.margin))
    # q is in the limits, finite and complete (every attempt keeps it so): no checks again
    pose = Pose.trusted(kernel.names, q, kernel.name_index, tree if kernel.mimic.followers else None)
    return IKResult(pose, errors, iterations, converged, cost, restarts, clearance,
                    angle_errors, tuple(missed))


def _prepare(
    tree: JointTree, start_pose: Pose, targets: Mapping[str, TargetLike], weights: Mapping[str, float] | None,
    tol: float, angle_tol: float,
) -> tuple[Kernel, Problem, list[float]]:
    """The tree's kernel, the problem, and the start pose clipped into the limits as a complete list."""
    kernel = kernel_for(tree)
    values: list[float] = tree.check_pose(start_pose).tolist()
    lower, upper = kernel.lower, kernel.upper
    q = [v if lo <= v <= hi else lo if v < lo else hi for v, lo, hi in zip(values, lower, upper)]
    angle_length = tol / angle_tol if tol > 0.0 else 1.0
    return kernel, Problem(tree, kernel, targets, weights, angle_length), kernel.complete(q)


def _warm(problem: Problem, e: list[Vec3], radius: float, reach: float) -> bool:
    """True when every target is within ``radius × reach`` and every angle within ``radius`` [rad]."""
    for (x, y, z), (tx, ty, tz), w in zip(e, problem.points, problem.weights):
        if w > 0.0 and (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2 > (radius * reach) ** 2:
            return False
    return not problem.frames or max(problem.angles(e).values()) <= radius


def step(
    tree: JointTree,
    pose: Pose,
    targets: Mapping[str, TargetLike],
    options: SolveOptions = DEFAULT_OPTIONS,
    *,
    weights: Mapping[str, float] | None = None,
) -> IKResult:
    """Exactly one CCD sweep from ``pose`` towards ``targets`` (effector name → xyz [m] or a
    :class:`Target`).

    The sweep runs in ``options.ordering`` (root first for :attr:`Ordering.ALTERNATE`); only
    ``options.tolerance`` is used besides, to decide ``converged``. ``weights`` (effector →
    weight ≥ 0, default 1 each, in place of a :class:`Target`'s ``weight``) weigh the squared
    errors. The total weighted squared error (orientation terms included) never increases and
    the result is inside the limits (``pose`` is clipped into them first).
    """
    tol = options.tolerance_for(tree.reach)
    kernel, problem, q = _prepare(tree, pose, targets, weights, tol, options.angle_tolerance)
    _SWEEPS[sweep_orders(options.ordering)[0]](kernel, problem, q)
    rots, pos, _ = kernel.frames(q)
    e = problem.positions(kernel, rots, pos)
    return _result(tree, kernel, problem, q, e, tol, options.angle_tolerance, 1, 0)


def _ccd(kernel: Kernel, problem: Problem, q: list[float], sweep: Sweep, tol: float, budget: int,
         stall: float) -> tuple[int, list[Vec3]]:
    """CCD sweeps until within ``tol``, ``budget`` sweeps, or a sweep gains less than ``stall``.

    Returns the number of sweeps and the effector positions [m] after the last one (the start's
    when ``budget`` is 0).
    """
    cost = math.inf
    sweeps = 0
    e: list[Vec3] | None = None
    while sweeps < budget:
        e = sweep(kernel, problem, q)
        sweeps += 1
        new, worst = problem.measure(e)
        if worst <= tol or new > cost * (1.0 - stall):
            break
        cost = new
    if e is None:  # no sweep ran (a budget of 0)
        rots, pos, _ = kernel.frames(q)
        e = problem.positions(kernel, rots, pos)
    return sweeps, e


def _attempt(kernel: Kernel, problem: Problem, q: list[float], attempt: Attempt, options: SolveOptions,
             tol: float, known, feasible, one_point: bool) -> tuple[int, float, float, list[Vec3]]:
    """One attempt on ``q`` (in place) in Python: ``(iterations, cost [m²], worst [m], positions)``.

    ``known`` is ``(frames, (positions, cost, worst))`` of ``q`` when the caller has them;
    ``one_point`` says :func:`~robopose.solver.polish_point.applies`; ``feasible`` is the
    clearance constraint, if any.
    """
    polish_steps = options.polish_budget
    budget = options.iterations_per_attempt
    sweep = (_POINT_SWEEPS if one_point else _SWEEPS)[attempt.order]
    if polish_steps is None:
        used, e = _ccd(kernel, problem, q, sweep, tol, budget, CCD_STALL_ALONE)
        cost, worst = problem.measure(e)
        return used, cost, worst, e
    point = one_point and feasible is None
    sweeps = min(options.ccd_sweeps, budget)
    frames, measured = known if known is not None else (None, None)
    used = 0
    if attempt.ccd and one_point and attempt.order is Ordering.ROOT_FIRST and sweeps:
        # the frames the sweeps carried spare the polish a forward pass; a settled arm
        # (neither more sweeps nor the polish move) ends the attempt
        used, stuck, carried, after = root_first_sweeps(kernel, problem, q, tol, sweeps, CCD_STALL)
        if stuck:
            e, cost, worst = after
            return used, cost, worst, e
        if point:
            frames, measured = carried, after
    elif attempt.ccd:
        used, _ = _ccd(kernel, problem, q, sweep, tol, sweeps, CCD_STALL)
    steps_left = min(polish_steps, budget - used)
    if point:
        cost, worst, steps, e = polish_point(kernel, problem, q, tol, steps_left, frames, measured)
    else:
        cost, worst, steps, e = polish(kernel, problem, q, tol, steps_left, frames, feasible, measured)
    return used + steps, cost, worst, e


def solve(
    tree: JointTree,
    start_pose: Pose,
    targets: Mapping[str, TargetLike],
    options: SolveOptions = DEFAULT_OPTIONS,
    *,
    weights: Mapping[str, float] | None = None,
) -> IKResult:
    """Move the effectors of ``tree`` to ``targets`` from ``start_pose``: effector name → xyz [m],
    or a :class:`Target` that may ask for a direction or an orientation as well.

    ``options`` (:class:`SolveOptions`) says how to search; ``weights`` (effector → weight ≥ 0,
    default 1 each) weigh the targets' squared errors. Each attempt runs up to
    ``options.ccd_sweeps`` CCD sweeps (stopping early when a sweep stalls), then up to
    ``options.polish_steps`` damped Gauss–Newton steps with the limits enforced. When every
    target is within ``warm_start_radius × tree.reach`` of the start (a drag in the editor) the
    first attempt polishes straight away. An attempt that ends short of the tolerance is
    followed by one from the start with CCD sweeps (in the other order for
    :attr:`Ordering.ALTERNATE`) and then by up to ``options.restarts`` attempts: in turn from a
    random pose with the root joint half a turn from the best pose so far, from the best pose
    with every joint moved at random, and from a random in-limit pose (seeded by
    ``options.seed``, so a call is deterministic); the best pose found is returned.
    ``options.iterations_per_attempt`` caps the sweeps plus steps of each attempt. Joint limits
    always hold in the result, and mimic followers follow their leaders. Converged means every
    position within the tolerance and every angle within ``options.angle_tolerance``.

    With ``options.avoid_collisions`` the result keeps its clearance margin where it can: the
    polish rejects steps that would break it, an attempt counts as converged only with it kept,
    and a pose that keeps it beats any that does not when choosing between attempts. A target
    reachable only in contact comes back with ``converged=False`` and the pose's ``clearance``.
    Unknown effector names raise :class:`~robopose.errors.UnknownNameError`, a pose of another
    tree :class:`~robopose.errors.ModelError`; an unreachable target is a normal result with
    ``converged=False`` and the closest pose found.
    """
    tol = options.tolerance_for(tree.reach)
    angle_tol = options.angle_tolerance
    kernel, problem, start = _prepare(tree, start_pose, targets, weights, tol, angle_tol)
    avoid = options.avoid_collisions
    feasible = None if avoid is None else avoid.clear
    # the compiled attempts, when they are the backend and cover the problem
    accelerated = backend.compiled() if avoid is None else None
    fast = (accelerated.CompiledProblem(kernel, problem) if accelerated and accelerated.handles(problem)
            else None)
    if fast is not None:
        frames = None
        cost0, worst0, e = fast.evaluate(start)
    else:
        frames = kernel.frames_of(start)
        e = problem.positions(kernel, frames[0], frames[1])
        cost0, worst0 = problem.measure(e)
    worst = worst0
    start_e = e
    if worst <= tol and (avoid is None or avoid.clear(start)):
        return _result(tree, kernel, problem, start, e, tol, angle_tol, 0, 0, avoid, cost0)
    polish_steps = options.polish_budget
    budget = options.iterations_per_attempt
    radius = options.warm_start_radius
    # without orientation terms the worst distance is at hand
    warm = polish_steps is not None and (_warm(problem, e, radius, tree.reach) if problem.frames
                                         else worst <= radius * tree.reach)
    flip: int | None = None  # the joint a half-turned restart turns, found when one is made
    idle: tuple[int, ...] | None = None  # the joints no target depends on, found when a restart is made
    one_point = applies(problem)  # one point target: the sweeps and the polish of ccd_point, polish_point
    rng: random.Random | None = None
    best_q, best_cost, best_e, iterations, repeats = start, math.inf, e, 0, 0
    best_ok = False  # whether the best pose keeps the clearance (always, without avoidance)
    tried = 0
    for attempt in plan(kernel, problem, options.ordering, warm, options.restarts):
        tried += 1
        if attempt.start is Seed.START:
            q = list(start)
        else:
            rng = rng or random.Random(options.seed)
            q = near(kernel, best_q, rng) if attempt.start is Seed.NEAR_BEST else random_pose(kernel, rng)
            if attempt.start is Seed.TURNED:  # planned only when there is a joint to turn
                flip = flip_joint(kernel, problem) if flip is None else flip
                if flip is not None:
                    q[flip] = half_turn(kernel, flip, best_q[flip])
            idle = idle_joints(kernel, problem) if idle is None else idle
            for j in idle:  # joints no target depends on stay as the caller left them
                q[j] = start[j]
            kernel.complete(q)
        if fast is not None:
            used, cost, worst, e = fast.attempt(q, attempt.ccd, attempt.order is Ordering.ROOT_FIRST,
                                                options.ccd_sweeps, polish_steps, budget, tol)
        else:
            first = not attempt.ccd and attempt.start is Seed.START
            known = (frames, (start_e, cost0, worst0)) if first else None
            used, cost, worst, e = _attempt(kernel, problem, q, attempt, options, tol, known, feasible,
                                            one_point)
        iterations += used
        ok = feasible is None or feasible(q)
        if worst <= tol and ok:
            best_q, best_e, best_cost = q, e, cost
            break
        # A pose that keeps the clearance beats any that does not, whatever their errors.
        if (ok and not best_ok) or (ok == best_ok and cost < best_cost * (1.0 - SAME_ERROR)):
            best_q, best_cost, best_e, best_ok, repeats = q, cost, e, ok, 0
        elif (ok == best_ok and attempt.start is not Seed.NEAR_BEST
              and cost <= best_cost * (1.0 + SAME_ERROR)):
            # The same closest pose again: most likely the target is out of reach. Attempts near
            # the best pose do not count, since they often fall back into it when it is not.
            repeats += 1
            if repeats >= REPEATS_TO_GIVE_UP:
                break
    final = best_cost if math.isfinite(best_cost) else None
    return _result(tree, kernel, problem, best_q, best_e, tol, angle_tol, iterations, tried - 1, avoid, final)
