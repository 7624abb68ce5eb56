"""The solver's attempts compiled with numba (the optional extra ``robopose[fast]``).

:func:`robopose.solver.solve` keeps its search (the attempts, their starts, the choice of the
best) in Python and hands each attempt's arithmetic, the CCD sweeps and the polish, to the
compiled functions here, which repeat the Python ones over arrays. They cover every problem but
two the Python code handles alone: a mimic group that carries a target, and collision avoidance.
See :mod:`robopose.solver.backend` for how the compiled path is chosen.

Importing this package imports numba; :mod:`robopose.solver.backend` does so only when the
compiled path is first used.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from robopose.solver.compiled import cache

cache.install()  # before any compiled function is decorated (the imports below decorate them)

from robopose.model import Effector, Joint, JointTree  # noqa: E402
from robopose.solver.compiled.attempt import attempt, evaluate  # noqa: E402
from robopose.solver.compiled.pack import kernel_arrays, problem_arrays  # noqa: E402
from robopose.solver.kernel import Kernel, Vec3, kernel_for  # noqa: E402
from robopose.solver.polish_point import applies  # noqa: E402
from robopose.solver.problem import Problem  # noqa: E402

__all__ = ["CompiledProblem", "handles", "warm_up"]


def handles(problem: Problem) -> bool:
    """True when the compiled attempts solve ``problem`` (no mimic group carrying a target)."""
    return not any(problem.coupled)


class CompiledProblem:
    """One problem's arrays, and the compiled attempt and evaluation on them."""

    __slots__ = ("data", "e", "kernel", "layout", "one_point")

    def __init__(self, kernel: Kernel, problem: Problem) -> None:
        self.kernel = kernel_arrays(kernel)
        self.layout, self.data = problem_arrays(kernel, problem)
        self.e = np.empty((len(problem.points), 3))
        self.one_point = applies(problem)  # the sweeps' settled rule and carried frames, as ik.solve

    def _entries(self) -> list[Vec3]:
        # rows as lists, not tuples: every reader of entries unpacks them, and making tuples costs
        return cast("list[Vec3]", self.e.tolist())

    def evaluate(self, q: list[float]) -> tuple[float, float, list[Vec3]]:
        """``(cost [m²], worst [m], entries)`` of joint values ``q``."""
        cost, worst = evaluate(self.kernel, self.data, np.array(q), self.e)
        return cost, worst, self._entries()

    def attempt(self, q: list[float], ccd_first: bool, root_first: bool, sweeps: int,
                polish_steps: int | None, budget: int, tol: float) -> tuple[int, float, float, list[Vec3]]:
        """An attempt on ``q`` (in place): ``(iterations, cost [m²], worst [m], entries)``."""
        values = np.array(q)
        used, cost, worst = attempt(self.kernel, self.layout, self.data, values, ccd_first, root_first,
                                    self.one_point, sweeps, -1 if polish_steps is None else polish_steps,
                                    budget, tol, self.e)
        q[:] = values.tolist()
        return used, cost, worst, self._entries()


def warm_up() -> None:
    """Run one attempt on a two-joint arm: numba loads (or, the first time, compiles) the code
    for the argument types every problem passes."""
    tree = JointTree([Joint("a", None, lower=-3.0, upper=3.0),
                      Joint("b", "a", origin_xyz=(0.1, 0.0, 0.0), lower=-3.0, upper=3.0)],
                     [Effector("tip", "b", (0.1, 0.0, 0.0))])
    kernel = kernel_for(tree)
    problem = CompiledProblem(kernel, Problem(tree, kernel, {"tip": (0.05, 0.1, 0.0)}))
    q = [0.0, 0.0]
    problem.evaluate(q)
    problem.attempt(q, True, True, 2, 30, 100, 1e-6)
