"""Command limiting: every goal is clamped to the joint limits and to the velocity cap per tick.

Clamps are counted per joint, never silent. A target that starts outside the limits (a servo
moved by hand) is led back in at the capped speed rather than snapped to the limit: the step cap
wins over the position clamp, so the arm never jumps.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

TOLERANCE = 1e-12  # [rad or m] a change smaller than this is not a clamp


@dataclass(frozen=True)
class ClampCounts:
    """How many ticks each joint's command was clamped: to its limits, or to its step cap."""

    joints: tuple[str, ...]
    position: tuple[int, ...]
    velocity: tuple[int, ...]

    @property
    def total(self) -> int:
        return sum(self.position) + sum(self.velocity)

    def format(self) -> str:
        if not self.total:
            return "clamps: none"
        parts = [f"{n} (limit {p}, speed {v})" for n, p, v in zip(self.joints, self.position, self.velocity)
                 if p or v]
        return f"clamps: {self.total}: " + ", ".join(parts)


class CommandLimiter:
    """Clamps commands for joints ``names`` to ``[lower, upper]`` [rad or m] and to
    ``velocity_cap`` [unit/s] times the tick's duration."""

    def __init__(self, names: Sequence[str], lower: np.ndarray, upper: np.ndarray,
                 velocity_cap: np.ndarray) -> None:
        self.names = tuple(names)
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.velocity_cap = np.asarray(velocity_cap, dtype=float)
        self._position = np.zeros(len(self.names), dtype=np.int64)
        self._velocity = np.zeros(len(self.names), dtype=np.int64)

    def limit(self, target: np.ndarray, previous: np.ndarray, dt: float) -> np.ndarray:
        """The command to send after ``previous`` when ``target`` is wanted ``dt`` [s] later."""
        # ufuncs rather than np.clip: a tick runs this on a handful of values, where the
        # call overhead is what counts.
        inside = np.minimum(np.maximum(target, self.lower), self.upper)
        self._position += np.abs(inside - target) > TOLERANCE
        step = self.velocity_cap * dt
        out = np.minimum(np.maximum(inside, previous - step), previous + step)
        self._velocity += np.abs(out - inside) > TOLERANCE
        return out

    def counts(self) -> ClampCounts:
        return ClampCounts(self.names, tuple(int(v) for v in self._position),
                           tuple(int(v) for v in self._velocity))

    def reset(self) -> None:
        self._position[:] = 0
        self._velocity[:] = 0
