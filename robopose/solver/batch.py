"""Batch inverse kinematics: :func:`solve_many` solves N independent problems at once.

Every problem runs the attempts of :func:`~robopose.solver.solve` (a polish-only warm start, CCD
from the start in each order, then restarts), but each attempt runs on all the problems still
unsolved together, vectorised with numpy (:mod:`~robopose.solver.batch_ccd`,
:mod:`~robopose.solver.batch_polish`): the per-call overhead of numpy is paid once per batch
instead of once per problem. Problems drop out as they converge, so the cost follows the hard
ones; the last few of a polish finish in the single solver's polish, which a numpy pass over a
handful of problems would not beat, and the few still unsolved when the restarts are spent get
one more try with :func:`~robopose.solver.solve`. See docs/solver.md, "Batch IK".
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np

from robopose.errors import OptionError
from robopose.model import JointTree, Pose
from robopose.solver.batch_ccd import Layout, complete, sweep
from robopose.solver.batch_frames import Arr, frames
from robopose.solver.batch_lsq import angles, measure
from robopose.solver.batch_polish import Finish, polish
from robopose.solver.batch_seeds import Seeds
from robopose.solver.batch_targets import layout_of, pick, points_of, starts_of
from robopose.solver.ik import REPEATS_TO_GIVE_UP, SAME_ERROR, solve
from robopose.solver.kernel import kernel_for
from robopose.solver.options import DEFAULT_OPTIONS, Ordering, SolveOptions
from robopose.solver.polish import polish as single_polish
from robopose.solver.problem import Problem

_CODES = {Ordering.ROOT_FIRST: 1, Ordering.TIP_FIRST: 2}

#: At most this many problems still unsolved when the batch's restarts are spent (and not given
#: up as out of reach) get one more try with the single solver, one by one.
SINGLE_FALLBACK = 16


class BatchResult(NamedTuple):
    """The outcome of :func:`solve_many` for N problems.

    ``poses`` (N, joints) [rad or m] in tree order, followers set, inside the limits;
    ``errors`` (N, targets) the distance [m] of each target's effector from its target, columns
    in the order of ``effectors``; ``converged`` (N,) every positively weighted target within
    the tolerance; ``iterations`` (N,) CCD sweeps plus polish trials over all attempts;
    ``names`` the joint names of the columns of ``poses``; ``angle_errors`` (N, targets) the
    angle [rad] between each target's direction or orientation and the effector's (0 for a
    target that asks for neither).
    """

    poses: np.ndarray
    errors: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    effectors: tuple[str, ...]
    names: tuple[str, ...]
    angle_errors: np.ndarray

    def pose(self, i: int) -> Pose:
        """Problem ``i``'s result as a :class:`~robopose.model.Pose`."""
        return Pose(self.names, self.poses[i])


class _Best:
    """The best pose found so far per problem and what it costs."""

    def __init__(self, q: Arr, cost: Arr, worst: Arr) -> None:
        self.q, self.cost, self.worst = q, cost, worst
        self.repeats = np.zeros(cost.size, dtype=int)
        self.iterations = np.zeros(cost.size, dtype=int)

    def offer(self, idx: Arr, q: Arr, cost: Arr, worst: Arr, tol: float) -> tuple[Arr, Arr]:
        """Take the poses ``q`` (joints × len(idx)) of problems ``idx`` where they are better.

        Returns two masks over ``idx``: taken, and not taken but as good as the best within
        ``SAME_ERROR`` (the same closest pose found again)."""
        old = self.cost[idx]
        better = ((worst <= tol) & (self.worst[idx] > tol)) | (cost < old * (1.0 - SAME_ERROR))
        better |= (cost < old) & (worst <= tol)
        take = idx[better]
        self.q[:, take] = q[:, better]
        self.cost[take], self.worst[take] = cost[better], worst[better]
        self.repeats[take] = 0
        return better, ~better & (cost <= old * (1.0 + SAME_ERROR))


#: How an attempt starts its rows: polish only, or CCD sweeps root first or tip first before it.
POLISH_ONLY, ROOT_FIRST, TIP_FIRST = 0, 1, 2
#: Polish steps of one batch attempt: a problem that converges takes 1–5 (measured on the
#: OpenMANIPULATOR-X); one still short after this many is stuck and better restarted.
BATCH_POLISH_STEPS = 8
#: Trials (steps taken or refused) of one batch attempt's polish, and steps in a row gaining
#: under half the error after which it counts as stuck.
BATCH_TRIALS = 8
BATCH_SLOW_STEPS = 2
#: Attempts run side by side per unsolved problem in one restart round (half-turned, near the
#: best pose, random in each order), repeated up to MAX_REPEATS times while the round has fewer
#: than WIDE problems.
ROUND = 4
MAX_REPEATS = 4
WIDE = 64


def _attempt(kernel, layout: Layout, q: Arr, goals, tol: float, options: SolveOptions, codes: Arr,
             finish: Finish, groups: Arr | None = None) -> tuple[Arr, Arr, Arr]:
    """One attempt on every column of ``q`` (in place): the CCD sweeps ``codes`` asks for per
    column (:data:`POLISH_ONLY`, :data:`ROOT_FIRST`, :data:`TIP_FIRST`), then the polish of all
    of them together. ``groups`` numbers the problem of each column when several attempts at one
    problem run side by side: once one is solved the others stop. Returns ``(cost, worst,
    iterations)`` per column."""
    n = q.shape[1]
    budget = options.iterations_per_attempt
    used = np.zeros(n, dtype=int)
    steps = options.polish_budget
    sweeps = budget if steps is None else min(options.ccd_sweeps, budget)
    cost, worst = measure(layout, layout.entries(*frames(kernel, layout.needed, q)[:2]), goals)
    def unsolved(idx: Arr) -> Arr:
        left = worst[idx] > tol
        if groups is not None:
            solved = np.zeros(int(groups.max(initial=-1)) + 1, dtype=bool)
            solved[groups[worst <= tol]] = True
            left &= ~solved[groups[idx]]
        return idx[left]

    for code in (ROOT_FIRST, TIP_FIRST):
        idx = np.flatnonzero(codes == code)
        for _ in range(sweeps):
            todo = unsolved(idx)
            if todo.size == 0:
                break
            whole = todo.size == n
            sub = q if whole else q[:, todo]
            sub_goals = goals if whole else pick(goals, todo)
            e = sweep(kernel, layout, sub, sub_goals, code == ROOT_FIRST)
            if not whole:
                q[:, todo] = sub
            used[todo] += 1
            new_cost, new_worst = measure(layout, e, sub_goals)
            if steps is None:  # CCD alone: sweep while a sweep gains anything
                idx = todo[new_cost < cost[todo] * (1.0 - 1e-12)]
            cost[todo], worst[todo] = new_cost, new_worst
    if steps is not None:
        todo = unsolved(np.arange(n))
        swept = np.where(codes == POLISH_ONLY, 0, sweeps).max(initial=0)
        left = min(steps, BATCH_POLISH_STEPS, budget - swept)
        if todo.size and left > 0:
            sub = q[:, todo]
            sub_goals = pick(goals, todo)
            c2, w2, trials = polish(kernel, layout, sub, sub_goals, tol, left,
                                    lambda i, values, k: finish(int(todo[i]), values, k),
                                    BATCH_TRIALS, BATCH_SLOW_STEPS, None if groups is None else groups[todo])
            q[:, todo] = sub
            cost[todo], worst[todo] = c2, w2
            used[todo] += trials
    return cost, worst, used


def solve_many(
    tree: JointTree,
    start: Pose | np.ndarray | Sequence[Pose],
    targets: Mapping[str, object],
    options: SolveOptions = DEFAULT_OPTIONS,
    *,
    weights: Mapping[str, float] | None = None,
    directions: Mapping[str, object] | None = None,
    orientations: Mapping[str, object] | None = None,
    orientation_weights: Mapping[str, float] | None = None,
    fallback: int = SINGLE_FALLBACK,
) -> BatchResult:
    """Solve N independent problems: move each effector of ``targets`` (name → (N, 3) points [m])
    to its i-th point in problem i, from ``start`` (one pose for all, or N: an (N, joints) array
    in tree order or a sequence of Poses).

    ``directions`` (name → (N, 3)) ask for the effector's axis along a world direction,
    ``orientations`` (name → (N, 3) roll-pitch-yaw [rad], (N, 4) quaternions x, y, z, w, or
    (N, 3, 3) rotations) for the effector frame's whole orientation, as a
    :class:`~robopose.solver.target.Target` does; an effector with either needs a position too.
    ``weights`` and ``orientation_weights`` (effector → weight ≥ 0, default 1) are those of a
    Target, the same for every problem. ``options`` as for :func:`~robopose.solver.solve`
    (tolerances, ordering, sweeps, polish, restarts, warm-start radius, seed; ``avoid_collisions``
    is not supported here). The attempts are those of :func:`~robopose.solver.solve`, each run on
    every problem still unsolved at once: a polish-only warm start where the start is close, CCD
    from the start in the first order, then rounds of :data:`ROUND` attempts side by side per
    problem (the other order from the start, half-turned, near the best pose, random starts)
    until ``options.restarts`` are spent. Up to ``fallback`` problems still unsolved then get one
    more try with :func:`~robopose.solver.solve`. Deterministic for a given seed. An unreachable
    target is a normal result: ``converged`` False and the closest pose found.
    """
    if options.avoid_collisions is not None:
        raise OptionError("avoid_collisions", options.avoid_collisions, "None for solve_many (use solve)")
    if isinstance(fallback, bool) or not isinstance(fallback, int) or fallback < 0:
        raise OptionError("fallback", fallback, "an integer ≥ 0")
    count, points = points_of(tree, targets)
    kernel = kernel_for(tree)
    tol = options.tolerance_for(tree.reach)
    angle_tol = options.angle_tolerance
    angle_length = tol / angle_tol if tol > 0.0 and angle_tol > 0.0 else 1.0
    layout, goals, names, single_targets = layout_of(tree, kernel, points, count, directions, orientations,
                                                     weights, orientation_weights, angle_length)
    start_q = starts_of(tree, start, count)
    e = layout.entries(*frames(kernel, layout.needed, start_q)[:2])
    cost, worst = measure(layout, e, goals)
    best = _Best(start_q.copy(), cost.copy(), worst.copy())

    def single(i: int) -> Problem:
        return Problem(tree, kernel, single_targets(i), None, angle_length)

    def run(todo: Arr, blocks: list[tuple[Arr, int, bool]]) -> None:
        """Attempts of the problems ``todo``: one block (start poses, code, whether a repeat of
        the best error counts towards giving up) per kind, all run in one batch."""
        if todo.size == 0 or not blocks:
            return
        idx = np.concatenate([todo] * len(blocks))

        def finish(i: int, values: list[float], steps: int) -> tuple[float, float, int]:
            c, w, used, _ = single_polish(kernel, single(int(idx[i])), values, tol, steps)
            return c, w, used

        q = np.concatenate([b[0] for b in blocks], axis=1)
        complete(kernel, q)
        codes = np.concatenate([np.full(todo.size, b[1]) for b in blocks])
        if not options.polish:
            codes[codes == POLISH_ONLY] = first
        sub_goals = pick(goals, idx)
        groups = np.concatenate([np.arange(todo.size)] * len(blocks)) if len(blocks) > 1 else None
        c2, w2, used = _attempt(kernel, layout, q, sub_goals, tol, options, codes, finish, groups)
        np.add.at(best.iterations, idx, used)
        improved = np.zeros(todo.size, dtype=bool)
        again = np.zeros(todo.size, dtype=bool)
        for b, block in enumerate(blocks):  # one kind at a time: a problem appears once in each
            rows = slice(b * todo.size, (b + 1) * todo.size)
            taken, same = best.offer(todo, q[:, rows], c2[rows], w2[rows], tol)
            improved |= taken
            if block[2]:
                again |= same
        # a round that finds only the same closest pose again counts once towards giving up,
        # however many of its attempts found it
        best.repeats[todo[again & ~improved]] += 1

    def pending() -> Arr:
        return np.flatnonzero((best.worst > tol) & (best.repeats < REPEATS_TO_GIVE_UP))

    first, other = ((ROOT_FIRST, TIP_FIRST) if options.ordering is Ordering.ALTERNATE
                    else (_CODES[options.ordering],) * 2)
    if options.polish:
        warm = np.flatnonzero((worst > tol) & (worst <= options.warm_start_radius * tree.reach))
        run(warm, [(start_q[:, warm], POLISH_ONLY, False)])
    todo = pending()
    run(todo, [(start_q[:, todo], first, False)])
    far = np.zeros(count, dtype=bool)
    for k, (x, y, z) in enumerate(goals[: layout.count]):
        if layout.weights[k] > 0.0:
            far |= np.sqrt(x * x + y * y + z * z) > kernel.chain_reach[layout.effectors[k]] * (1.0 + 1e-9)
    seeds = Seeds(kernel, layout.active, options.seed)
    if options.ordering is Ordering.ALTERNATE:  # the other order for those no restart can help
        todo = pending()
        todo = todo[far[todo]]
        run(todo, [(start_q[:, todo], other, True)])
    restarts = options.restarts
    round_ = 0
    while True:
        todo = pending()
        todo = todo[~far[todo]]  # beyond the chain's length: no restart can help
        if todo.size == 0:
            break
        blocks: list[tuple[Arr, int, bool]] = []
        if round_ == 0 and options.ordering is Ordering.ALTERNATE:
            blocks.append((start_q[:, todo], other, True))
        # a pass over few problems costs the same numpy calls as over many: few get more starts
        kinds = min(ROUND * max(1, min(MAX_REPEATS, WIDE // todo.size)), restarts)
        restarts -= kinds
        best_q = best.q[:, todo]
        for n in range(kinds):
            kind = n % ROUND
            if kind == 0:
                blocks.append((seeds.turned(best_q), POLISH_ONLY, True))
            elif kind == 1:
                blocks.append((seeds.near(best_q), POLISH_ONLY, False))
            else:
                blocks.append((seeds.random(best_q), first if kind == 2 else other, True))
        if not blocks:
            break
        run(todo, blocks)
        round_ += 1
    todo = pending()  # out of restarts, not given up as out of reach
    for i in todo[~far[todo]][:fallback]:
        result = solve(tree, Pose(tree.names, start_q[:, i]), single_targets(int(i)), options)
        best.iterations[i] += result.iterations
        q = result.pose.q[:, None].copy()
        one = layout.entries(*frames(kernel, layout.needed, q)[:2])
        c, w = measure(layout, one, pick(goals, np.array([i])))
        best.offer(np.array([i]), q, c, w, tol)
    e = layout.entries(*frames(kernel, layout.needed, best.q)[:2])
    errors = np.column_stack([np.sqrt((x - g[0]) ** 2 + (y - g[1]) ** 2 + (z - g[2]) ** 2)
                              for (x, y, z), g in zip(e[: layout.count], goals)])
    angle_errors = np.zeros_like(errors)
    if layout.frames:
        turned = angles(layout, e, goals)
        for row, (k, _, _) in enumerate(layout.frames):
            angle_errors[:, k] = turned[row]
    _, worst = measure(layout, e, goals)
    return BatchResult(best.q.T.copy(), errors, worst <= tol, best.iterations, names, tree.names,
                       angle_errors)


__all__ = ["SINGLE_FALLBACK", "BatchResult", "solve_many"]
