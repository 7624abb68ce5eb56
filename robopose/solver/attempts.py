"""The attempts :func:`~robopose.solver.solve` makes: where each starts and how it searches."""

from __future__ import annotations

import math
import random
from collections.abc import Iterator
from enum import Enum
from typing import NamedTuple

from robopose.solver.kernel import FIXED, REVOLUTE, Kernel
from robopose.solver.options import Ordering
from robopose.solver.problem import Problem


class Seed(Enum):
    """Where an attempt of :func:`~robopose.solver.solve` starts."""

    START = "start"
    """The caller's start pose."""
    RANDOM = "random"
    """A uniformly random in-limit pose."""
    TURNED = "turned"
    """A random pose whose root joint is half a turn from where the best attempt left it."""
    NEAR_BEST = "near best"
    """The best pose so far with every joint moved by a random fraction of its range."""


class Attempt(NamedTuple):
    """One attempt: where it starts, the CCD sweep order (``ROOT_FIRST`` or ``TIP_FIRST``) and
    whether it runs CCD sweeps before the polish (``ccd=False``: polish only; without the polish
    such an attempt runs CCD in ``order`` all the same). A tuple: made per attempt, it is cheap."""

    start: Seed
    order: Ordering
    ccd: bool = True


#: The attempts from the start pose, made once (a NamedTuple made with a keyword costs): polish
#: only, and CCD then the polish, per sweep order.
_POLISH_START = {o: Attempt(Seed.START, o, ccd=False) for o in (Ordering.ROOT_FIRST, Ordering.TIP_FIRST)}
_CCD_START = {o: Attempt(Seed.START, o) for o in (Ordering.ROOT_FIRST, Ordering.TIP_FIRST)}

#: The kinds of restart, in turn. Measured on the two-effector OpenMANIPULATOR-X (docs/solver.md):
#: this order solved all of 1,800 targets; half-turned and near-best alone did too but, rarely
#: ending on the same closest pose twice, took 50 % longer to give up on an unreachable target.
RESTART_CYCLE = (Seed.TURNED, Seed.NEAR_BEST, Seed.RANDOM)


def sweep_orders(ordering: Ordering) -> tuple[Ordering, Ordering]:
    """The first sweep order and the other one: root first then tip first for ``ALTERNATE``."""
    if ordering is Ordering.ALTERNATE:
        return Ordering.ROOT_FIRST, Ordering.TIP_FIRST
    return ordering, ordering


def plan(kernel: Kernel, problem: Problem, ordering: Ordering, warm: bool,
         restarts: int) -> Iterator[Attempt]:
    """The attempts of :func:`~robopose.solver.solve`, made lazily (the common case of a first
    attempt that converges pays for nothing else).

    A warm start first polishes from the start pose; then CCD from the start in the first order
    (and, for ``ALTERNATE``, in the other). Restarts cycle through :data:`RESTART_CYCLE`: the
    half-turned and near-best ones only polish, since a CCD sweep would turn the root back to
    face the targets, into the basin earlier attempts fell into; random ones alternate the
    orders. Without a joint to turn (:func:`flip_joint`) a random start takes the half-turned
    one's place.
    """
    first, other = sweep_orders(ordering)
    if warm:
        yield _POLISH_START[other]
    yield _CCD_START[first]
    if ordering is Ordering.ALTERNATE:
        yield _CCD_START[other]
    if problem.unreachable(kernel):
        return
    turn = flip_joint(kernel, problem) is not None
    cycle = RESTART_CYCLE if turn else tuple(Seed.RANDOM if s is Seed.TURNED else s for s in RESTART_CYCLE)
    for n in range(restarts):
        kind = cycle[n % len(cycle)]
        if kind is Seed.RANDOM:
            yield Attempt(kind, first if n % 2 == 0 else other)
        else:
            yield Attempt(kind, other, ccd=False)


def flip_joint(kernel: Kernel, problem: Problem) -> int | None:
    """The first active revolute joint with room to turn half a turn, if there is one."""
    for j in problem.active:
        if kernel.kind[j] == REVOLUTE and kernel.upper[j] - kernel.lower[j] >= math.pi:
            return j
    return None


def half_turn(kernel: Kernel, j: int, value: float) -> float:
    """``value`` [rad] turned by π, whichever way stays inside joint ``j``'s limits."""
    lo, hi = kernel.lower[j], kernel.upper[j]
    turned = value + math.pi if value + math.pi <= hi else value - math.pi
    return min(max(turned, lo), hi)


def random_pose(kernel: Kernel, rng: random.Random) -> list[float]:
    """A uniformly random in-limit pose; continuous joints draw from one turn."""
    q = []
    for lo, hi in zip(kernel.lower, kernel.upper):
        lo2, hi2 = max(lo, -math.pi), min(hi, math.pi)
        if lo2 > hi2:  # a range entirely beyond ±π
            lo2, hi2 = lo, min(hi, lo + 2 * math.pi)
        q.append(rng.uniform(lo2, hi2) if hi2 > lo2 else lo2)
    return q


#: Standard deviation of a :attr:`Seed.NEAR_BEST` move, as a fraction of the joint's range.
NEAR_SPREAD = 0.3


def near(kernel: Kernel, best: list[float], rng: random.Random) -> list[float]:
    """``best`` with each joint moved by a normal step of ``NEAR_SPREAD`` × its range, clipped."""
    q = []
    for v, lo, hi in zip(best, kernel.lower, kernel.upper):
        span = min(hi, v + math.pi) - max(lo, v - math.pi)
        q.append(min(max(v + rng.gauss(0.0, NEAR_SPREAD * span), lo), hi))
    return q


def idle_joints(kernel: Kernel, problem: Problem) -> tuple[int, ...]:
    """The independent joints that move but carry no target of ``problem``: a restart keeps
    them where the start has them (a gripper stays as it is when the arm's tip is targeted)."""
    active = set(problem.active)
    return tuple(j for j in range(kernel.n)
                 if kernel.kind[j] != FIXED and kernel.independent[j] and j not in active)
