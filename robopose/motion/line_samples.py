"""A straight segment's solved joint values and the monotone cubic through them.

:mod:`robopose.motion.cartesian` solves a straight-line segment once on a grid; sampling it
anywhere in between is one Hermite step on these slopes (Fritsch–Butland, as the smooth
tracks use, with shape-preserving three-point ends), so a curve between two solved samples
never overshoots them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def monotone_slopes(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Monotone cubic (Fritsch–Butland) slopes at knots ``t`` (K,) of values ``y`` (K, N)."""
    h = np.diff(t)[:, None]
    d = np.diff(y, axis=0) / h
    m = np.zeros_like(y)
    if len(t) == 2:
        m[:] = d[0]
        return m
    w1, w2 = 2 * h[1:] + h[:-1], h[1:] + 2 * h[:-1]
    same = d[:-1] * d[1:] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = (w1 + w2) / (w1 / d[:-1] + w2 / d[1:])
    m[1:-1] = np.where(same, mean, 0.0)
    for end, (h0, h1, d0, d1) in ((0, (h[0], h[1], d[0], d[1])), (-1, (h[-1], h[-2], d[-1], d[-2]))):
        edge = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)  # three-point, kept shape-preserving
        edge = np.where(np.sign(edge) != np.sign(d0), 0.0, edge)
        m[end] = np.where((np.sign(d0) != np.sign(d1)) & (np.abs(edge) > 3 * np.abs(d0)), 3 * d0, edge)
    return m


@dataclass(frozen=True, eq=False)
class SolvedLine:
    """A straight segment's joint values (K, N) at knot ``times`` (K,) [s] and their monotone
    cubic's ``slopes``; ``error`` is the largest distance from the line [m] and ``angle`` the
    largest angle from the turn [rad] found at the knots and at every interval's midpoint."""

    times: np.ndarray
    q: np.ndarray
    slopes: np.ndarray
    error: float
    angle: float = 0.0

    def sample(self, times: np.ndarray) -> np.ndarray:
        """Joint values (T, N) at ``times`` [s] within the segment."""
        t = np.clip(np.asarray(times, dtype=float), self.times[0], self.times[-1])
        k = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        h = (self.times[k + 1] - self.times[k])[:, None]
        x = ((t - self.times[k])[:, None]) / h
        y0, y1, m0, m1 = self.q[k], self.q[k + 1], self.slopes[k], self.slopes[k + 1]
        x2, x3 = x * x, x * x * x
        return ((2 * x3 - 3 * x2 + 1) * y0 + (x3 - 2 * x2 + x) * h * m0
                + (-2 * x3 + 3 * x2) * y1 + (x3 - x2) * h * m1)
