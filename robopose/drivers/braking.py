"""Braking: the ticks that bring a moving arm to rest within the acceleration caps.

A soft stop blends to the exit pose with :func:`robopose.motion.plan_transition`, whose profiles
start at rest. When a stop interrupts a motion at speed, the player first brakes along the way
the arm was heading: every joint slows at a constant rate over the same number of ticks, so all
reach zero velocity together, and no joint's step changes by more than its acceleration cap
allows in one tick. The blend then starts from where the brake ended, at rest.
"""

from __future__ import annotations

import math

import numpy as np

from robopose.drivers.link import ArmLink


def acceleration_caps(link: ArmLink) -> np.ndarray:
    """Each servoed joint's acceleration cap [rad/s² or m/s²] in link order; NaN where the
    config gives none."""
    return np.array([math.nan if s.spec.max_acceleration is None else s.spec.max_acceleration
                     for s in link.servos])


def brake_path(goal: np.ndarray, velocity: np.ndarray, caps: np.ndarray,
               rate_hz: float) -> np.ndarray:
    """The goals, one row per tick at ``rate_hz`` [Hz], that take an arm commanded to ``goal``
    [rad or m] at ``velocity`` [unit/s] to rest without exceeding ``caps`` [unit/s²].

    Joints with a NaN cap slow down with the others and do not set the duration. The rows
    stop one tick short of rest: the next tick repeats the last row. Empty when stopping in
    the next tick is already within the caps (or no joint has a cap)."""
    goal = np.asarray(goal, float)
    step = np.asarray(velocity, float) / rate_hz  # [unit/tick]
    caps = np.asarray(caps, float)
    capped = np.isfinite(caps)
    if not capped.any():
        return np.empty((0, goal.size))
    per_tick = caps[capped] / rate_hz**2  # the largest change of a step in one tick
    ticks = math.ceil(float(np.max(np.abs(step[capped]) / per_tick)) - 1e-9)
    if ticks <= 1:
        return np.empty((0, goal.size))
    # Step i (1-based) is step·(ticks − i)/ticks: each tick takes step/ticks ≤ the cap off it.
    factors = np.cumsum((ticks - np.arange(1, ticks)) / ticks)
    return goal[None, :] + factors[:, None] * step[None, :]
