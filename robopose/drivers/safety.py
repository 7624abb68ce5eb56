"""Command limiting: every goal is clamped to the joint limits and to the velocity cap over the
time that really passed, and the ticks are checked once more right before the wire.

Clamps are counted per joint, never silent. A target that starts outside the limits (a servo
moved by hand) is led back in at the capped speed rather than snapped to the limit: the step cap
wins over the position clamp, so the arm never jumps. A target that is not a finite number is
never clamped into something plausible: :meth:`CommandLimiter.limit` refuses it
(:class:`~robopose.errors.UnsafeCommand`), and so does :func:`check_wire` on the ticks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robopose.errors import UnsafeCommand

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
        """The command to send after ``previous`` when ``target`` is wanted ``dt`` [s] later.

        ``dt`` is the time the step may take: a streamer passes ``min(nominal period, time
        since the previous command)``, so ticks bunched up after a late one cannot catch up.
        Raises :class:`~robopose.errors.UnsafeCommand` for a target that is not finite."""
        target = np.asarray(target, dtype=float)
        finite = np.isfinite(target)
        if not finite.all():
            k = int(np.flatnonzero(~finite)[0])
            raise UnsafeCommand(self.names[k], float(target[k]))
        if not (dt >= 0.0 and math.isfinite(dt)):
            raise ValueError(f"a step takes a finite time >= 0 [s], got {dt!r}")
        # ufuncs rather than np.clip: a tick runs this on a handful of values, where the
        # call overhead is what counts.
        inside = np.minimum(np.maximum(target, self.lower), self.upper)
        self._position += np.abs(inside - target) > TOLERANCE
        step = self.velocity_cap * dt
        out = np.minimum(np.maximum(inside, previous - step), previous + step)
        self._velocity += np.abs(out - inside) > TOLERANCE
        return out

    def within_step(self, target: np.ndarray, previous: np.ndarray, dt: float) -> bool:
        """Whether :meth:`limit` would pass ``target`` (clamped into the limits) after
        ``previous`` unchanged by the step cap over ``dt`` [s]: the one statement of the step
        rule for callers that must decide whether a goal needs a planned move first. Counts
        nothing."""
        inside = np.minimum(np.maximum(np.asarray(target, dtype=float), self.lower), self.upper)
        return bool(np.all(np.abs(inside - previous) <= self.velocity_cap * dt + TOLERANCE))

    def counts(self) -> ClampCounts:
        return ClampCounts(self.names, tuple(int(v) for v in self._position),
                           tuple(int(v) for v in self._velocity))

    def reset(self) -> None:
        self._position[:] = 0
        self._velocity[:] = 0


def step_bound_ticks(velocity_cap: np.ndarray, dt: float, joint_per_tick: np.ndarray) -> np.ndarray:
    """The largest change of Goal Position [ticks] a step of ``dt`` [s] may make at
    ``velocity_cap`` [unit/s]: the exact step plus one tick, since both ends are rounded."""
    return np.floor(np.asarray(velocity_cap, float) * dt / joint_per_tick + 1e-9) + 1.0


def check_wire(names: Sequence[str], ticks: np.ndarray, previous: np.ndarray | None,
               low: np.ndarray, high: np.ndarray, max_step: np.ndarray | None) -> None:
    """The last look at Goal Position ticks before a Sync Write: each within ``low..high``
    [ticks] and, when ``previous`` and ``max_step`` are given, at most ``max_step`` [ticks]
    from the goal sent before. Raises :class:`~robopose.errors.UnsafeCommand` naming the
    first joint that is not; it is a check that must never fire, not a clamp."""
    bad = (ticks < low) | (ticks > high)
    if previous is not None and max_step is not None:
        step_bad = np.abs(ticks - previous) > max_step
    else:
        step_bad = np.zeros(len(names), dtype=bool)
    if bad.any() or step_bad.any():
        k = int(np.flatnonzero(bad | step_bad)[0])
        if bad[k] or previous is None or max_step is None:
            reason = f"{int(ticks[k])} ticks is outside {int(low[k])}..{int(high[k])} on the wire"
        else:
            reason = (f"{int(ticks[k])} ticks is {int(abs(ticks[k] - previous[k]))} ticks from the "
                      f"previous goal {int(previous[k])}, over the {int(max_step[k])} the cap allows")
        raise UnsafeCommand(names[k], float(ticks[k]), reason)
