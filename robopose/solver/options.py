"""How :func:`~robopose.solver.solve` searches: one frozen value instead of a dozen keywords."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from robopose.errors import OptionError
from robopose.solver.avoid import CollisionAvoidance

#: Default tolerance as a fraction of the tree's reach (``JointTree.reach``).
DEFAULT_RELATIVE_TOL = 1e-5
#: Default angle tolerance [rad] of direction and orientation targets.
DEFAULT_ANGLE_TOL = 1e-3
#: Start errors below this fraction of the reach count as a drag: polish without CCD first.
WARM_RADIUS = 0.05
#: A CCD sweep gaining less than this fraction of the error ends the sweeps before the polish.
CCD_STALL = 0.05
#: The same for CCD without the polish, which sweeps on to a fixed point.
CCD_STALL_ALONE = 1e-12


class Ordering(Enum):
    """The order in which a CCD sweep visits the joints."""

    TIP_FIRST = "tip-first"
    """Deepest joint first, the classic CCD order."""
    ROOT_FIRST = "root-first"
    """Root first: large joints move first and the wrist corrects last."""
    ALTERNATE = "alternate"
    """Root first, and tip first on the next attempt: each escapes starts where the other stalls."""


@dataclass(frozen=True)
class SolveOptions:
    """How :func:`~robopose.solver.solve` (and :func:`~robopose.solver.step`) search.

    - ``tolerance`` [m]: every positively weighted target within it counts as converged;
      ``None`` is ``DEFAULT_RELATIVE_TOL × tree.reach``.
    - ``angle_tolerance`` [rad]: the same for the angle of every direction or orientation target.
    - ``ordering``: the CCD sweep order (:class:`Ordering`); :func:`~robopose.solver.step`
      sweeps root first for :attr:`Ordering.ALTERNATE`.
    - ``iterations_per_attempt``: CCD sweeps plus polish steps one attempt may take (≥ 1).
    - ``ccd_sweeps``: CCD sweeps before the polish in an attempt (fewer when a sweep gains
      under 5 %).
    - ``polish`` / ``polish_steps``: finish each attempt with up to this many damped
      Gauss–Newton steps. Without the polish an attempt is CCD alone, sweeping until converged,
      a fixed point or ``iterations_per_attempt``.
    - ``restarts``: attempts from other starts (half-turned, near the best pose, random) after
      those from the start pose.
    - ``warm_start_radius``: when every target is within this fraction of the reach of where
      the start puts it (a drag in the editor), and every angle within this many radians, the
      first attempt only polishes.
    - ``seed``: the restarts' random draws (a call is deterministic).
    - ``avoid_collisions``: a clearance the result keeps where it can
      (:class:`~robopose.solver.avoid.CollisionAvoidance`); ``None`` checks nothing.

    Plain CCD, as in the original editor: ``SolveOptions(ordering=Ordering.TIP_FIRST,
    polish=False, restarts=0, iterations_per_attempt=N)``.
    """

    tolerance: float | None = None
    angle_tolerance: float = DEFAULT_ANGLE_TOL
    ordering: Ordering = Ordering.ALTERNATE
    iterations_per_attempt: int = 100
    ccd_sweeps: int = 2
    polish: bool = True
    polish_steps: int = 30
    restarts: int = 30
    warm_start_radius: float = WARM_RADIUS
    seed: int = 0
    avoid_collisions: CollisionAvoidance | None = None

    def __post_init__(self) -> None:
        if self.tolerance is not None and not (math.isfinite(self.tolerance) and self.tolerance >= 0):
            raise OptionError("tolerance", self.tolerance, "a finite number ≥ 0 [m] or None")
        if isinstance(self.angle_tolerance, bool) or not (
                isinstance(self.angle_tolerance, (int, float)) and math.isfinite(self.angle_tolerance)
                and self.angle_tolerance > 0):
            raise OptionError("angle_tolerance", self.angle_tolerance, "a finite number > 0 [rad]")
        if not isinstance(self.ordering, Ordering):
            raise OptionError("ordering", self.ordering, "an Ordering")
        for name, least in (("iterations_per_attempt", 1), ("ccd_sweeps", 0), ("polish_steps", 0),
                            ("restarts", 0), ("seed", None)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or (least is not None and value < least):
                raise OptionError(name, value, "an integer" + ("" if least is None else f" ≥ {least}"))
        if not (math.isfinite(self.warm_start_radius) and self.warm_start_radius >= 0):
            raise OptionError("warm_start_radius", self.warm_start_radius, "a finite number ≥ 0")

    def tolerance_for(self, reach: float) -> float:
        """The tolerance [m] in force for a tree of ``reach`` [m]."""
        return DEFAULT_RELATIVE_TOL * reach if self.tolerance is None else float(self.tolerance)

    @property
    def polish_budget(self) -> int | None:
        """Polish steps per attempt, ``None`` without the polish."""
        return self.polish_steps if self.polish else None


#: The options :func:`~robopose.solver.solve` and :func:`~robopose.solver.step` use when given none.
DEFAULT_OPTIONS = SolveOptions()
