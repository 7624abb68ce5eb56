"""What the curves view plots, as numbers: joint values over the shown time, their velocity and
acceleration, the limits and servo caps, and where a value maps on screen. No pygame.

Velocity and acceleration are finite differences of the samples, as the pre-flight check
computes them; the caps are those it checks against (:func:`robopose.motion.mimic_limits.caps`:
a leader's servo caps narrowed by its followers').
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robopose.model import Arm
from robopose.motion import Animation, Timeline
from robopose.motion.mimic_limits import caps
from robopose.ui.timeline.dope_cells import key_table
from robopose.ui.timeline.played import played_samples

SAMPLES = 240  # samples across the shown time


@dataclass(frozen=True)
class Curves:
    """Samples of ``joints`` at ``times`` [s]: ``values`` (T, J) [rad or m], ``velocity``
    [/s] and ``acceleration`` [/s²] (None unless asked for)."""

    joints: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray
    velocity: np.ndarray | None = None
    acceleration: np.ndarray | None = None


def sample_curves(animation: Animation, joints: tuple[str, ...], start: float, span: float,
                  derivatives: bool, count: int = SAMPLES) -> Curves:
    """``joints`` sampled ``count`` times across ``[start, start + span]`` [s], as played
    (straight-line segments as solved, :mod:`robopose.ui.timeline.played`)."""
    times = np.linspace(start, start + span, count)
    columns = [animation.tree.index(n) for n in joints]
    values = played_samples(animation, times)[:, columns] if len(animation.timeline) else \
        np.zeros((count, len(joints)))
    if not derivatives:
        return Curves(joints, times, values)
    velocity = np.asarray(np.gradient(values, times, axis=0))
    acceleration = np.asarray(np.gradient(velocity, times, axis=0))
    return Curves(joints, times, values, velocity, acceleration)


def value_range(arm: Arm, joints: tuple[str, ...], timeline: Timeline | None = None
                ) -> tuple[float, float]:
    """The values the value graph spans [rad or m]: the joints' finite limits and their key
    values, with a margin (the same for drawing and for dragging a key)."""
    lows, highs = [], []
    for name in joints:
        lo, hi = arm.tree.limits(name)
        if math.isfinite(lo) and math.isfinite(hi):
            lows.append(lo)
            highs.append(hi)
        if timeline is not None and len(timeline):
            table = key_table(timeline)
            col = timeline.tree.names.index(name)
            keyed = table.values[table.mask[:, col], col]
            if keyed.size:
                lows.append(float(keyed.min()))
                highs.append(float(keyed.max()))
    if not lows:
        return (-math.pi, math.pi)
    lo, hi = min(lows), max(highs)
    if hi - lo < 1e-6:
        lo, hi = lo - 0.5, hi + 0.5
    margin = 0.06 * (hi - lo)
    return (lo - margin, hi + margin)


def joint_caps(arm: Arm, name: str) -> tuple[float | None, float | None]:
    """The velocity and acceleration caps in force on ``name`` [/s, /s²] (None: none)."""
    velocity, acceleration = caps(arm, name)
    return velocity.value, acceleration.value


def to_y(value: float, lo: float, hi: float, top: int, height: int) -> float:
    """Screen y [px] of ``value`` in a graph from ``top`` of ``height`` spanning [lo, hi]."""
    return top + height - (value - lo) / (hi - lo) * height


def to_ys(values: np.ndarray, lo: float, hi: float, top: int, height: int) -> np.ndarray:
    """:func:`to_y` of every value."""
    return top + height - (values - lo) / (hi - lo) * height


def units_per_px(lo: float, hi: float, height: int) -> float:
    return (hi - lo) / max(height, 1)
