"""Segment interpolation: the curve a joint follows between two key values.

Every segment becomes a cubic polynomial in the time since the segment started,
``q(τ) = a + b·τ + c·τ² + d·τ³`` for τ ∈ [0, h] [s], so sampling is a gather and a Horner
step whatever the interpolation:

* ``STEP`` — a constant (the jump to the next value happens at the next knot);
* ``LINEAR`` — a straight line;
* ``SMOOTH`` — a cubic Hermite curve with monotone (Fritsch–Carlson / PCHIP) knot slopes,
  unless a key's tangent sets another slope (:mod:`robopose.motion.tangents`);
* ``EASE`` — a cubic Hermite curve with zero end slopes (smoothstep: ease in and out).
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
    if not left * right > 0.0:  # also a NaN secant: zero is the slope that cannot overshoot
        return 0.0
    w1 = 2.0 * h_right + h_left
    w2 = h_right + 2.0 * h_left
    # (w1 + w2) / (w1/left + w2/right), without dividing by a secant that may be subnormal
    return (w1 + w2) * (left * right) / (w1 * right + w2 * left)


def coefficients(shape, v0, v1, h, m0, m1) -> np.ndarray:
    """Polynomial coefficients ``(a, b, c, d)`` of segments, shape (..., 4).

    ``v0``/``v1`` are the end values, ``h`` the durations [s], ``m0``/``m1`` the end slopes
    [unit/s] of Hermite segments (ignored by the others). Arguments broadcast together.
    """
    shape, v0, v1, h, m0, m1 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in
                                                     (shape, v0, v1, h, m0, m1)))
    out = np.zeros((*shape.shape, 4))
    out[..., 0] = v0
    # A constant segment (a hold, maybe shorter than its time resolves) uses no secant.
    h = np.where((shape == CONST) | ~(h > 0.0), 1.0, h)
    secant = (v1 - v0) / h
    line = shape == LINE
    out[..., 1] = np.where(line, secant, 0.0)
    herm = shape == HERMITE
    out[..., 1] = np.where(herm, m0, out[..., 1])
    out[..., 2] = np.where(herm, (3.0 * secant - 2.0 * m0 - m1) / h, 0.0)
    out[..., 3] = np.where(herm, (m0 + m1 - 2.0 * secant) / (h * h), 0.0)
    return out


def polynomial(coeffs: np.ndarray, tau) -> np.ndarray:
    """Values of the polynomials ``coeffs`` (..., 4) at local times ``tau`` [s]."""
    a, b, c, d = np.moveaxis(np.asarray(coeffs), -1, 0)
    return ((d * tau + c) * tau + b) * tau + a


def derivatives(coeffs: np.ndarray, tau) -> tuple[np.ndarray, np.ndarray]:
    """Velocity [unit/s] and acceleration [unit/s²] of the polynomials at ``tau`` [s]."""
    _, b, c, d = np.moveaxis(np.asarray(coeffs), -1, 0)
    return (3.0 * d * tau + 2.0 * c) * tau + b, 6.0 * d * tau + 2.0 * c
