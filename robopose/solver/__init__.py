"""Inverse kinematics: closed-form cyclic coordinate descent, polished by damped least squares.

:func:`solve` moves named effectors to target points [m] (or :class:`Target` values that ask for a
direction or an orientation too) and returns an :class:`IKResult`;
:func:`step` runs exactly one CCD sweep; :func:`solve_many` solves N problems at once
(:class:`BatchResult`); :class:`SolveOptions` says how they search. See docs/solver.md for the
algorithm and its figures.
"""

from robopose.solver.angle import best_angle
from robopose.solver.avoid import CollisionAvoidance
from robopose.solver.batch import BatchResult, solve_many
from robopose.solver.ik import IKResult, solve, step
from robopose.solver.options import DEFAULT_ANGLE_TOL, DEFAULT_RELATIVE_TOL, Ordering, SolveOptions
from robopose.solver.target import Aim, Part, Target

__all__ = ["DEFAULT_ANGLE_TOL", "DEFAULT_RELATIVE_TOL", "Aim", "BatchResult", "CollisionAvoidance",
           "IKResult", "Ordering", "Part", "SolveOptions", "Target", "best_angle", "solve", "solve_many",
           "step"]
