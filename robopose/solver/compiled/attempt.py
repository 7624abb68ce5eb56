"""One attempt of :func:`robopose.solver.solve`, compiled: CCD sweeps then the polish, as the
Python attempt runs them (:func:`robopose.solver.ik._attempt`)."""

from __future__ import annotations

import numpy as np
from numba import njit

from robopose.solver.compiled.forward import frames, measured, positions
from robopose.solver.compiled.polish import polish
from robopose.solver.compiled.sweeps import ccd, root_first_sweeps
from robopose.solver.options import CCD_STALL, CCD_STALL_ALONE


@njit(cache=True)
def evaluate(kernel, data, q, e):
    """The entries of ``q`` into ``e``; returns ``(cost [m²], worst [m])``."""
    n = q.shape[0]
    rots, pos, axes = np.empty((n, 9)), np.empty((n, 3)), np.empty((n, 3))
    frames(kernel[0], kernel[1], kernel[2], q, rots, pos, axes)
    positions(data[0], data[1], data[2], data[3], rots, pos, e)
    return measured(data, e)


@njit(cache=True)
def attempt(kernel, layout, data, q, ccd_first, root_first, one_point, sweeps, polish_steps, budget, tol, e):
    """An attempt on ``q`` (in place), its entries left in ``e``; returns ``(iterations, cost [m²],
    worst [m])``.

    ``ccd_first``: CCD sweeps (up to ``sweeps``, in the order ``root_first`` says) before the
    polish; ``polish_steps`` < 0: no polish, sweeps until converged, a fixed point or ``budget``;
    ``one_point``: a one-point problem, whose root-first sweeps hand their frames to the polish
    and end the attempt on a settled arm (:func:`robopose.solver.ccd_point.root_first_sweeps`).
    """
    n = q.shape[0]
    rots, pos, axes = np.empty((n, 9)), np.empty((n, 3)), np.empty((n, 3))
    if polish_steps < 0:
        used = ccd(kernel, layout, data, q, root_first, tol, budget, CCD_STALL_ALONE, rots, pos, axes, e)
        cost, worst = measured(data, e)
        return used, cost, worst
    sweeps = min(sweeps, budget)
    used = 0
    cost = worst = 0.0
    carried = False
    if ccd_first and one_point and root_first and sweeps > 0:
        used, stuck, cost, worst = root_first_sweeps(kernel, layout, data, q, tol, sweeps, CCD_STALL, rots,
                                                     pos, axes, e)
        if stuck:
            return used, cost, worst
        carried = True
    elif ccd_first:
        used = ccd(kernel, layout, data, q, root_first, tol, sweeps, CCD_STALL, rots, pos, axes, e)
    if not carried:
        frames(kernel[0], kernel[1], kernel[2], q, rots, pos, axes)
        positions(data[0], data[1], data[2], data[3], rots, pos, e)
        cost, worst = measured(data, e)
    cost, worst, steps = polish(kernel, layout, data, q, tol, min(polish_steps, budget - used), pos, axes, e,
                                cost, worst)
    return used + steps, cost, worst
