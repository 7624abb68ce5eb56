"""Damped least squares (Levenberg–Marquardt) with joint limits over many problems at once.

The step of :mod:`robopose.solver.polish`, each float an (n,) array: minimise
``|√w (t − e) − J dq|² + λ |dq|²`` over the free joints, in task space (``J Jᵀ``) or joint space
(``Jᵀ J``), whichever is smaller, by a Cholesky factorisation written out over the arrays. Each
problem has its own damping: a trial that lowers its error is taken (damping ÷ 10), one that does
not is refused (damping × 10). Limits: a joint on a bound whose step points outwards is frozen
(its column zeroed) and the step recomputed; the rest is clamped, a revolute value a whole turn
past one bound into the other taking that value. A leader's column is the chain rule, its own
plus each follower's times the multiplier. Problems that are done (within the tolerance, out of
steps, stalled, or at full damping) leave the arrays, so the cost follows the hard ones.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from robopose.solver.batch_ccd import Layout, complete
from robopose.solver.batch_frames import V3, Arr, frames
from robopose.solver.batch_lsq import columns, damped_step, measure
from robopose.solver.kernel import REVOLUTE, Kernel

TAU = 2.0 * math.pi
#: As in robopose.solver.polish: first damping relative to the mean squared column, and the
#: linear gain below which a refused step means nothing is left to gain.
INITIAL_DAMPING = 1e-4
STATIONARY = 1e-8
#: Trials (taken or refused steps) a problem may spend per allowed step.
TRIALS_PER_STEP = 3
#: Passes of the active set per step (the single polish loops until no joint is pinned; a
#: joint still pushed outwards after these is clamped).
PIN_PASSES = 1
#: Problems left below which ``finish`` takes over.
TAIL = 8

Finish = Callable[[int, list[float], int], tuple[float, float, int]]


def _wrapped(v: Arr, lower: float, upper: float) -> tuple[Arr, Arr]:
    """``v`` moved a whole turn towards the limits, and where that lands inside them."""
    shifted = np.where(v < lower, v + TAU, v - TAU)
    return shifted, (shifted >= lower) & (shifted <= upper)


def _merge(take: Arr, new: V3, old: V3) -> V3:
    """``new`` where ``take``, else ``old``."""
    return (np.where(take, new[0], old[0]), np.where(take, new[1], old[1]), np.where(take, new[2], old[2]))


class _State:
    """The arrays of the problems still being polished (one column each)."""

    def __init__(self, index: Arr, q: Arr, goals: list[V3], e: list[V3], pos, axes, cost: Arr,
                 worst: Arr) -> None:
        self.index, self.q, self.goals, self.e, self.pos, self.axes = index, q, goals, e, pos, axes
        self.groups: Arr | None = None
        self.cost, self.worst = cost, worst
        n = index.size
        self.mu = np.full(n, INITIAL_DAMPING)
        self.slow = np.zeros(n, dtype=int)
        self.steps = np.zeros(n, dtype=int)
        self.trials = np.zeros(n, dtype=int)
        self.rejected = np.zeros(n, dtype=bool)

    def take(self, keep: Arr, joints) -> None:
        """Keep only the problems where ``keep`` is True."""
        pick = lambda v: tuple(c[keep] for c in v)  # noqa: E731
        self.q = self.q[:, keep]
        self.goals = [pick(g) for g in self.goals]
        self.e = [pick(v) for v in self.e]
        for j in joints:
            self.pos[j] = pick(self.pos[j])
            self.axes[j] = pick(self.axes[j])
        for name in ("index", "cost", "worst", "mu", "slow", "steps", "trials", "rejected"):
            setattr(self, name, getattr(self, name)[keep])
        if self.groups is not None:
            self.groups = self.groups[keep]


def _settled(s: _State, done: Arr, tol: float) -> Arr:
    """``done`` and every attempt at a problem that another attempt has solved."""
    if s.groups is None:
        return done
    solved = np.zeros(int(s.groups.max(initial=-1)) + 1, dtype=bool)
    solved[s.groups[s.worst <= tol]] = True
    return done | solved[s.groups]


def polish(kernel: Kernel, layout: Layout, q: Arr, goals: list[V3], tol: float, max_steps: int,
           finish: Finish | None = None, max_trials: int | None = None, slow_steps: int = 4,
           groups: Arr | None = None):
    """Damped Gauss–Newton steps on every problem of ``q`` (joints × n, in place) towards
    ``goals`` until each is within ``tol`` [m], stalls or has taken ``max_steps`` steps.

    ``finish(i, q_i, steps)`` takes over problem ``i`` once at most :data:`TAIL` are left (one
    numpy pass over a handful of problems costs more than the single solver's float loops):
    it polishes ``q_i`` (a list, in place) with up to ``steps`` steps and returns ``(cost,
    worst, steps)``. Returns ``(cost, worst, trials)`` per problem: Σ w |t − e|² [m²], the
    largest distance [m] and the trials spent. ``groups`` (n,) numbers the problem each column
    is an attempt at, when attempts at the same problem run side by side: once one of them is
    within ``tol`` the others stop.
    """
    n = q.shape[1]
    rots, pos, axes = frames(kernel, layout.needed, q)
    e = layout.entries(rots, pos)
    cost, worst = measure(layout, e, goals)
    out_cost, out_worst, out_trials = cost.copy(), worst.copy(), np.zeros(n, dtype=int)
    if not layout.active or max_steps == 0:
        return out_cost, out_worst, out_trials
    active = layout.active
    # the joints whose pivots and axes the columns read
    joints = tuple(sorted({m for group in layout.members for m, _, _ in group} | set(active)))
    lower, upper, wrap = kernel.lower, kernel.upper, kernel.wrap_kind
    s = _State(np.arange(n), q[:, :].copy(), goals, e, list(pos), list(axes), cost, worst)
    s.groups = groups
    done = _settled(s, s.worst <= tol, tol)
    if max_trials is None:
        max_trials = TRIALS_PER_STEP * max_steps + 10
    while True:
        if done.any() and (8 * done.sum() >= done.size or done.all()):
            gone = s.index[done]
            q[:, gone] = s.q[:, done]
            out_cost[gone], out_worst[gone], out_trials[gone] = s.cost[done], s.worst[done], s.trials[done]
            if done.all():
                break
            s.take(~done, joints)
            done = done[~done]
        if finish is not None and done.size <= TAIL:
            for f, i in enumerate(s.index):
                values = s.q[:, f].tolist()
                left = min(max_steps - int(s.steps[f]), max_trials - int(s.trials[f]))
                c, w, used = finish(int(i), values, max(left, 0))
                q[:, i] = values
                out_cost[i], out_worst[i], out_trials[i] = c, w, s.trials[f] + used
            break
        live = ~done
        r = []
        for (ex, ey, ez), (tx, ty, tz), w in zip(s.e, s.goals, layout.roots):
            r += [w * (tx - ex), w * (ty - ey), w * (tz - ez)]
        cols = columns(kernel, layout, s.pos, s.axes, s.e)
        scale = sum(sum(v * v for v in c if v is not None) for c in cols) / len(cols)
        scale = np.where(scale > 0.0, scale, 1.0)
        dq, bad = damped_step(cols, r, s.mu * scale)
        lam = s.mu * scale
        lows = [s.q[j] <= lower[j] for j in active]
        highs = [s.q[j] >= upper[j] for j in active]
        free: list[Arr] | None = None
        for _ in range(PIN_PASSES):  # the active set: freeze joints pushed outwards on a bound
            pinned: list[Arr | None] = []
            for f, j in enumerate(active):
                out = (lows[f] & (dq[f] < 0.0)) | (highs[f] & (dq[f] > 0.0))
                if free is not None:
                    out &= free[f] > 0.0
                if out.any() and wrap[j] == REVOLUTE:
                    out &= ~_wrapped(s.q[j] + dq[f], lower[j], upper[j])[1]
                pinned.append(out if out.any() else None)
            hits = [p for p in pinned if p is not None]
            if not hits:
                break
            if free is None:
                free = [np.ones(done.size) for _ in active]
            for f, p in enumerate(pinned):
                if p is not None:
                    free[f][p] = 0.0
            # the problems with a new pin solve again, with the pinned columns zeroed: all of them
            # when they are many (cheaper than gathering and scattering the rows)
            pins = np.logical_or.reduce(hits)
            if 4 * np.count_nonzero(pins) > pins.size:
                masked = [[None if v is None else v * free[f] for v in c] for f, c in enumerate(cols)]
                again, bad_again = damped_step(masked, r, lam)
                dq = [np.where(pins, a, d) for a, d in zip(again, dq)]
                bad = np.where(pins, bad_again, bad)
                continue
            rows = np.flatnonzero(pins)
            masked = [[None if v is None else v[rows] * free[f][rows] for v in c] for f, c in enumerate(cols)]
            again, bad_again = damped_step(masked, [x[rows] for x in r], lam[rows])
            for f in range(len(active)):
                dq[f][rows] = again[f]
            bad[rows] = bad_again
        if free is not None:
            dq = [d * fr for d, fr in zip(dq, free)]
        trial = s.q.copy()
        for f, j in enumerate(active):
            v = s.q[j] + dq[f]
            lo, hi = lower[j], upper[j]
            outside = (v < lo) | (v > hi)
            if outside.any():
                if wrap[j] == REVOLUTE and not (math.isinf(lo) and math.isinf(hi)):
                    shifted, fits = _wrapped(v, lo, hi)
                    v = np.where(outside, np.where(fits, shifted, np.clip(v, lo, hi)), v)
                else:
                    v = np.clip(v, lo, hi)
            trial[j] = v
        complete(kernel, trial)
        rots2, pos2, axes2 = frames(kernel, layout.needed, trial)
        e2 = layout.entries(rots2, pos2)
        cost2, worst2 = measure(layout, e2, s.goals)
        accept = (cost2 < s.cost) & live & ~bad
        check = s.rejected & (s.mu <= 1e-2) & ~accept
        stationary = np.zeros(done.size, dtype=bool)
        if check.any():
            rest = list(r)
            for column, step in zip(cols, dq):
                for row, entry in enumerate(column):
                    if entry is not None:
                        rest[row] = rest[row] - entry * step
            gain = sum(x * x for x in r) - sum(x * x for x in rest)
            stationary = check & (gain <= STATIONARY * s.cost)
        s.slow = np.where(accept, np.where(cost2 > 0.5 * s.cost, s.slow + 1, 0), s.slow)
        if accept.all():
            s.q, s.e, s.cost, s.worst = trial, e2, cost2, worst2
            for j in joints:
                s.pos[j], s.axes[j] = pos2[j], axes2[j]
        else:
            s.q[:, accept] = trial[:, accept]
            s.e = [_merge(accept, v2, v) for v2, v in zip(e2, s.e)]
            for j in joints:
                s.pos[j] = _merge(accept, pos2[j], s.pos[j])
                s.axes[j] = _merge(accept, axes2[j], s.axes[j])
            s.cost = np.where(accept, cost2, s.cost)
            s.worst = np.where(accept, worst2, s.worst)
        s.mu = np.where(accept, np.maximum(s.mu * 0.1, 1e-9), s.mu * 10.0)
        s.rejected = ~accept
        s.steps += accept
        s.trials += live
        done = _settled(s, done | (s.worst <= tol), tol) | (
            (s.mu >= 1e6) | (s.slow >= slow_steps) | stationary | (s.steps >= max_steps)
            | (s.trials >= max_trials))
    return out_cost, out_worst, out_trials
