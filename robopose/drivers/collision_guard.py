"""The stream's last collision check: no goal that would drive the arm into itself or its world
is sent to a servo.

:class:`CollisionGuard` sits in :meth:`Streamer.command <robopose.drivers.streamer.Streamer.command>`
after the limiter and the conversion to ticks, so what it checks is exactly what the Sync Write
would carry. Each tick costs one single-pose clearance query of that goal. A step from the pose
commanded last to the new goal is admitted when both are clear by more than the margin and their
clearances add up to more than the step can close any pair (the bound of
:func:`robopose.motion.collision_check.motion_bounds`: it holds for any motion in which each
joint moves one way, which is how a servo goes from one goal to the next); where that bound is
too coarse (a joint turning next to a close pair it does not move) the step is halved along the
straight joint path, as the pre-flight does, up to :data:`STEP_QUERIES` queries. Otherwise the stream
holds the pose commanded last — keeps sending it — and :attr:`CollisionGuard.stop` says why. It
follows again once the wanted pose is clear and the straight path from the held pose to it is
clear (checked by halving, up to :data:`PATH_QUERIES` queries); each step after that is checked
as before. A stream that takes over an arm standing in contact (resting on the table) may move
it anywhere not deeper in contact than it stood, until it stands :data:`ESCAPE_CLEARANCE` clear
(right at the surface no step could be shown clear by the bound); from then on the rules above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robopose.collision import CollisionChecker
from robopose.model import Arm
from robopose.motion.collision_check import motion_bounds, pair_closing

PATH_QUERIES = 64  # clearance queries a path check may spend before it counts as blocked
STEP_QUERIES = 8  # the same for one tick's step, where the bound alone is too coarse
ESCAPE_CLEARANCE = 0.002  # [m] beyond the margin: a stream that started in contact has left it


@dataclass(frozen=True)
class CollisionStop:
    """Why a stream stopped following: the nearest pair ``first``/``second`` at the goal it
    refused, their ``clearance`` [m] (negative: overlap), and whether the goal itself touched
    (``False``: the step there was too close to rule a contact out)."""

    first: str
    second: str
    clearance: float
    at_goal: bool

    def describe(self) -> str:
        what = ("would hit" if self.clearance <= 0 else "would come within "
                f"{self.clearance * 1000:.1f} mm of") if self.at_goal else "comes too close to"
        depth = (f"overlap {-self.clearance * 1000:.1f} mm" if self.clearance < 0
                 else f"clearance {self.clearance * 1000:.1f} mm")
        return (f"holding at the last collision-free pose: {self.first} {what} {self.second} "
                f"({depth})")


class CollisionGuard:
    """Admits or refuses each goal of a stream (see the module docstring); ``margin`` [m] is
    the clearance every commanded pose keeps (0: not touching)."""

    def __init__(self, arm: Arm, margin: float = 0.0, checker: CollisionChecker | None = None) -> None:
        if arm.collision is None:
            raise ValueError(f"arm {arm.name!r} has no collision geometry")
        self.checker = checker or CollisionChecker(arm.tree, arm.collision)
        self.weights = motion_bounds(arm.tree, self.checker)
        self.margin = float(margin)
        self.stop: CollisionStop | None = None
        self.stops = 0  # how often the stream stopped following
        self._q: np.ndarray | None = None
        self._clear = np.inf
        self._floor = 0.0  # [m] the deepest a stream that started in contact may go
        self._checked: tuple[bytes, bool] | None = None  # the last wanted pose tried while held
        self._tree = arm.tree

    @property
    def holding(self) -> bool:
        return self.stop is not None

    def reset(self, q: np.ndarray) -> None:
        """``q`` (full pose [rad or m]) is commanded now without a check: the pose the servos
        stand at (torque on, a hold, a lead-in). Ends a hold."""
        self._q = np.array(q, dtype=float)
        self._clear = self._clearance(self._q)
        self._floor = min(self._clear, 0.0)
        self.stop = None
        self._checked = None

    def _clearance(self, q: np.ndarray) -> float:
        """The clearance of one pose beyond the margin [m] (negative: closer, or overlap)."""
        return float(self.checker.clearance(q)) - self.margin

    def closing(self, dq: np.ndarray) -> float:
        """How far [m] any checked pair can close in over a step ``dq``: the most any pair's two
        link moves add up to. Pairs the config allows are not counted, nor is a world body's
        move (it has none): two fingers moving alike do not double a bound on finger–table."""
        bodies = self.checker.pair_bodies
        if not len(bodies):
            return 0.0
        return float(pair_closing(self.weights, bodies, np.asarray(dq)[None, :]).max())

    def admit(self, goal: np.ndarray, wanted: np.ndarray) -> bool:
        """Whether ``goal`` (the full pose about to be sent; kept, not copied, when admitted)
        may go out after the last one; ``wanted`` is the pose the caller asked for (limits
        applied), used to end a hold."""
        if self._q is None:
            self.reset(goal)
            return self._clear > 0
        if self._clear > 0 and self.stop is not None and not self._may_follow(wanted):
            return False
        clear = self._clearance(goal)
        if self._floor < 0 or self._clear <= 0:
            # Leaving the contact it stood in when the stream took over: never deeper than
            # that. Right at the surface no step could be shown clear by the bound, so this
            # holds until the arm stands ESCAPE_CLEARANCE away.
            ok = clear >= self._floor
        else:
            ok = clear > 0 and (clear + self._clear > self.closing(goal - self._q)
                                or self.path_clear(self._q, self._clear, goal, clear, STEP_QUERIES))
        if ok:
            self._q, self._clear = goal, clear  # the caller hands over a fresh array
            if clear >= ESCAPE_CLEARANCE:
                self._floor = 0.0  # out of contact: from here on every step is checked
            self.stop = None
            self._checked = None
            return True
        if self.stop is None:
            self.stops += 1
        self.stop = self._why(goal, clear)
        return False

    def admit_servo_goal(self, base: np.ndarray, indices: np.ndarray, goal: np.ndarray,
                         wanted: np.ndarray) -> bool:
        """:meth:`admit` for a stream's goal: ``goal`` and ``wanted`` [rad or m] are the
        servoed joints' values (link order, ``wanted`` already inside the limits), at tree
        ``indices`` of the full pose ``base``. Full pose arrays rather than Pose objects, since
        this runs every tick. Mimic joints follow their leaders."""
        full = base.copy()
        full[indices] = goal
        if self._tree.followers:
            full = self._tree.complete(full)
        if not self.holding:  # the wanted pose only matters for ending a hold
            return self.admit(full, full)
        inside = full.copy()
        inside[indices] = wanted
        if self._tree.followers:
            inside = self._tree.complete(inside)
        return self.admit(full, inside)

    def _why(self, goal: np.ndarray, clear: float) -> CollisionStop:
        contacts = self.checker.contacts(goal)
        if not contacts:
            return CollisionStop("-", "-", clear + self.margin, clear <= 0)
        c = contacts[0]
        return CollisionStop(c.first, c.second, c.distance, clear <= 0)

    def _may_follow(self, wanted: np.ndarray) -> bool:
        key = np.asarray(wanted, dtype=float).tobytes()
        if self._checked is not None and self._checked[0] == key:
            return self._checked[1]
        assert self._q is not None, "only a guard that commanded a pose holds"
        ok = self.path_clear(self._q, self._clear, np.asarray(wanted, dtype=float))
        self._checked = (key, ok)
        return ok

    def path_clear(self, a: np.ndarray, clear_a: float, b: np.ndarray,
                   clear_b: float | None = None, budget: int = PATH_QUERIES) -> bool:
        """Whether the straight joint path from ``a`` to ``b`` (clearances beyond the margin
        [m]; ``clear_b`` computed when not given) stays clear, halving until every piece is
        cleared by the bound; more than ``budget`` queries count as blocked."""
        if clear_b is None:
            clear_b = self._clearance(b)
        if clear_a <= 0 or clear_b <= 0:
            return False
        pending: list[tuple[np.ndarray, float, np.ndarray, float]] = [(a, clear_a, b, clear_b)]
        while pending:
            lo, c_lo, hi, c_hi = pending.pop()
            if c_lo + c_hi > self.closing(hi - lo):
                continue
            budget -= 1
            if budget < 0:
                return False
            mid = 0.5 * (lo + hi)
            c_mid = self._clearance(mid)
            if c_mid <= 0:
                return False
            pending += [(lo, c_lo, mid, c_mid), (mid, c_mid, hi, c_hi)]
        return True
