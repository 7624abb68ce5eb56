"""Joint values [rad or m] ↔ servo positions [ticks]: pure functions and a vectorised map.

The conversion itself is :mod:`robopose.model.ticks` (the simulator uses it too); this module
rounds, converts ranges and maps many servos at once, refusing what must not reach the wire.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from robopose.errors import UnsafeCommand
from robopose.model import ServoModel, ServoSpec
from robopose.model.ticks import joint_to_ticks_exact, tick_line, ticks_to_joint

__all__ = ["ROUNDING_SLACK", "TickMap", "intersect", "joint_range_to_ticks", "joint_to_ticks",
           "joint_to_ticks_exact", "ticks_range_to_joint", "ticks_to_joint"]

ROUNDING_SLACK = 1.0  # [ticks] how far past its range a goal may round before it is refused


def joint_to_ticks(value: float, spec: ServoSpec, model: ServoModel) -> int:
    """The nearest servo position [ticks] for joint value ``value`` [rad or m]."""
    return round(joint_to_ticks_exact(value, spec, model))


def ticks_range_to_joint(low: int, high: int, spec: ServoSpec, model: ServoModel) -> tuple[float, float]:
    """The joint interval [rad or m] that servo positions ``low..high`` [ticks] cover."""
    a, b = ticks_to_joint(low, spec, model), ticks_to_joint(high, spec, model)
    return (min(a, b), max(a, b))


def joint_range_to_ticks(lower: float, upper: float, spec: ServoSpec, model: ServoModel) -> tuple[int, int]:
    """The whole-tick interval inside joint interval [lower, upper] [rad or m]; an interval
    narrower than a tick that holds no whole tick gives the tick nearest its middle."""
    a = joint_to_ticks_exact(lower, spec, model)
    b = joint_to_ticks_exact(upper, spec, model)
    lo, hi = math.ceil(min(a, b) - 1e-9), math.floor(max(a, b) + 1e-9)
    if lo > hi:
        lo = hi = round((a + b) / 2)
    return (lo, hi)


def intersect(a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float] | None:
    """The intersection of two closed intervals, or ``None`` when they do not overlap."""
    lo, hi = max(a[0], b[0]), min(a[1], b[1])
    return (lo, hi) if lo <= hi else None


class TickMap:
    """Joint values ↔ ticks for several servos at once (arrays in the given servo order).

    ``tick_low``/``tick_high`` [ticks] bound every goal :meth:`to_ticks` produces: the range
    the limits in force allow, widened by :meth:`lead_in_from` to take in where a servo stands
    outside it, but never past ``hard_low``/``hard_high`` [ticks] (what the servo accepts;
    default: the limits' range).

    :meth:`to_ticks` is the very last check before the wire: it refuses (raises
    :class:`~robopose.errors.UnsafeCommand`) a value that is not finite or that lies more than a
    tick's rounding outside that range, rather than converting it; callers clamp first.
    """

    def __init__(self, specs: Sequence[ServoSpec], models: Sequence[ServoModel],
                 tick_low: Sequence[int], tick_high: Sequence[int],
                 hard_low: Sequence[int] | None = None, hard_high: Sequence[int] | None = None) -> None:
        self.names = tuple(s.joint for s in specs)
        lines = [tick_line(s, m) for s, m in zip(specs, models)]
        self._scale = np.array([scale for scale, _ in lines], dtype=float)
        self._bias = np.array([bias for _, bias in lines], dtype=float)
        self.strict_low = np.array(tick_low, dtype=np.int64)
        self.strict_high = np.array(tick_high, dtype=np.int64)
        self.hard_low = self.strict_low if hard_low is None else np.array(hard_low, dtype=np.int64)
        self.hard_high = self.strict_high if hard_high is None else np.array(hard_high, dtype=np.int64)
        self.tick_low = self.strict_low.copy()
        self.tick_high = self.strict_high.copy()

    def lead_in_from(self, ticks: np.ndarray) -> None:
        """Let goals reach back to ``ticks`` [ticks] (where the servos stand now) when that is
        outside the limits' range, so a command limiter can lead a servo in at its capped speed
        instead of the clamp snapping it to the edge; always within the hard range."""
        ticks = np.asarray(ticks, dtype=np.int64)
        # A servo standing one tick past a limit is at the limit: its value rounds there (the
        # range's ends are the limits rounded inwards). The hold is moved that tick, no wider
        # range is opened for it.
        ticks = np.where((ticks > self.strict_high) & (ticks <= self.strict_high + 1),
                         self.strict_high, ticks)
        ticks = np.where((ticks < self.strict_low) & (ticks >= self.strict_low - 1),
                         self.strict_low, ticks)
        self.tick_low = np.maximum(np.minimum(self.strict_low, ticks), self.hard_low)
        self.tick_high = np.minimum(np.maximum(self.strict_high, ticks), self.hard_high)

    def to_ticks(self, q: np.ndarray) -> np.ndarray:
        """Goal positions [ticks, int64] for joint values ``q`` [rad or m]. A value within a
        tick of the range is rounded into it; anything else (NaN, ±inf, a value the limits
        never allowed) raises :class:`~robopose.errors.UnsafeCommand` naming the joint."""
        q = np.asarray(q, dtype=float)
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused below
            exact = self._bias + self._scale * q
        # One comparison that NaN fails too: `not (low <= x <= high)` is true for NaN.
        ok = (exact >= self.tick_low - ROUNDING_SLACK) & (exact <= self.tick_high + ROUNDING_SLACK)
        if not ok.all():
            k = int(np.flatnonzero(~ok)[0])
            value = float(q[k])
            reason = ("not a finite number" if not np.isfinite(value) else
                      f"{exact[k]:.6g} ticks is outside {self.tick_low[k]}..{self.tick_high[k]}")
            raise UnsafeCommand(self.names[k], value, reason)
        ticks = np.rint(exact).astype(np.int64)
        return np.minimum(np.maximum(ticks, self.tick_low), self.tick_high)

    def to_joint(self, ticks: np.ndarray) -> np.ndarray:
        """Joint values [rad or m] at positions ``ticks``."""
        return (np.asarray(ticks, dtype=float) - self._bias) / self._scale

    @property
    def joint_per_tick(self) -> np.ndarray:
        """The size of one tick in joint units [rad or m], per servo."""
        return 1.0 / np.abs(self._scale)
