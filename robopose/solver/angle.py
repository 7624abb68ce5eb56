"""The in-limit angle of least error when the error is one sinusoid of the angle."""

from __future__ import annotations

import math

TAU = 2.0 * math.pi


def best_angle(q: float, c: float, s: float, lower: float, upper: float) -> float:
    """The in-limit angle [rad] of least error, the unconstrained optimum being ``q + atan2(s, c)``.

    The error is ``−ρ cos(θ − q − φ)``, unimodal on the circle: the optimum, moved by whole turns
    into ``[lower, upper]`` when that is possible, is the constrained minimum; otherwise the
    minimum is at whichever bound has the lower error.
    """
    if c == 0.0 and s == 0.0:
        return q
    phi = math.atan2(s, c)
    best = q + phi
    if lower <= best <= upper:
        return best
    turns = math.ceil((lower - best) / TAU)
    wrapped = best + turns * TAU
    if wrapped <= upper:
        return min(max(wrapped, lower), upper)
    return lower if math.cos(lower - best) >= math.cos(upper - best) else upper
