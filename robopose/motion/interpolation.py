"""Segment interpolation: the curve a joint follows between two key values.

Every segment is evaluated as one of three shapes over the normalised time ``u`` in [0, 1]:
a constant (hold, or a step that jumps at the segment's end), a straight line, or a cubic
Hermite curve with given end slopes. ``SMOOTH`` is the Hermite curve with monotone
(Fritsch–Carlson / PCHIP) slopes, ``EASE`` the Hermite curve with zero end slopes
(smoothstep: eased linear in and out).
"""

from __future__ import annotations

from enum import Enum

import numpy as np


class Interpolation(str, Enum):
    """How the segment that follows a key frame is interpolated."""

    STEP = "step"  # hold the key's value, jump to the next key's value at its time
    LINEAR = "linear"  # constant velocity; velocity jumps at the keys
    SMOOTH = "smooth"  # monotone cubic (PCHIP), C1, never leaves the range of its two keys
    EASE = "ease"  # cubic that starts and ends at rest (ease in / ease out)


# Shape codes of compiled segments (see robopose.motion.tracks).
CONST = 0
LINE = 1
HERMITE = 2

SHAPE_OF = {
    Interpolation.STEP: CONST,
    Interpolation.LINEAR: LINE,
    Interpolation.SMOOTH: HERMITE,
    Interpolation.EASE: HERMITE,
}


def pchip_slope(left: float, right: float, h_left: float, h_right: float) -> float:
    """The monotone slope at a knot from the secants either side [unit/s].

    Zero where the secants differ in sign or either is zero (a local extremum or a flat
    neighbour), else the weighted harmonic mean of Fritsch and Butland, which is never more
    than three times the smaller secant — the condition that keeps a cubic Hermite segment
    monotone, so it cannot overshoot its end values.
    """
    if left * right <= 0.0:
        return 0.0
    w1 = 2.0 * h_right + h_left
    w2 = h_right + 2.0 * h_left
    return (w1 + w2) / (w1 / left + w2 / right)


def evaluate(shape, u, v0, v1, h, m0, m1):
    """Values of segments at normalised times ``u`` (arrays broadcast together).

    ``v0``/``v1`` are the end values, ``h`` the durations [s] and ``m0``/``m1`` the end
    slopes [unit/s] (used by Hermite segments only). The basis is written so that ``u = 0``
    gives exactly ``v0`` and ``u = 1`` exactly ``v1``.
    """
    u2 = u * u
    u3 = u2 * u
    h00 = 2.0 * u3 - 3.0 * u2 + 1.0
    h01 = 3.0 * u2 - 2.0 * u3
    out = h00 * v0 + h01 * v1 + h * (m0 * (u3 - 2.0 * u2 + u) + m1 * (u3 - u2))
    line = shape == LINE
    if np.any(line):
        out = np.where(line, (1.0 - u) * v0 + u * v1, out)
    const = shape == CONST
    if np.any(const):
        out = np.where(const, np.where(u >= 1.0, v1, v0), out)
    return out


def evaluate_one(shape: int, u: float, v0: float, v1: float, h: float, m0: float, m1: float) -> float:
    """:func:`evaluate` for one segment and one time, in plain floats."""
    if shape == CONST:
        return v1 if u >= 1.0 else v0
    if shape == LINE:
        return (1.0 - u) * v0 + u * v1
    u2 = u * u
    u3 = u2 * u
    return ((2.0 * u3 - 3.0 * u2 + 1.0) * v0 + (3.0 * u2 - 2.0 * u3) * v1
            + h * (m0 * (u3 - 2.0 * u2 + u) + m1 * (u3 - u2)))


def derivatives_one(shape: int, u: float, v0: float, v1: float, h: float, m0: float,
                    m1: float) -> tuple[float, float]:
    """Velocity [unit/s] and acceleration [unit/s²] of one segment at normalised time ``u``
    (inside the segment: a step's jump and a line's corners are not seen here)."""
    if shape == CONST:
        return 0.0, 0.0
    if shape == LINE:
        return (v1 - v0) / h, 0.0
    d = v1 - v0
    velocity = 6.0 * (u - u * u) * d / h + (3.0 * u * u - 4.0 * u + 1.0) * m0 + (3.0 * u * u - 2.0 * u) * m1
    acceleration = (6.0 - 12.0 * u) * d / (h * h) + ((6.0 * u - 4.0) * m0 + (6.0 * u - 2.0) * m1) / h
    return velocity, acceleration
