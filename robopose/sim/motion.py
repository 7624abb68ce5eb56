"""The motion model of a simulated servo: a velocity- and acceleration-limited approach.

Each step drives the velocity toward ``sign(d) * min(v_max, sqrt(2 a |d|))`` (``d`` the distance
left) by at most ``a * dt``, which traces the e-Manual's trapezoidal profile (a triangle when the
move is too short to reach ``v_max``) and also handles a new goal arriving mid-move. Units are
encoder ticks, seconds, ticks/s and ticks/s².
"""

from __future__ import annotations

import math
from typing import NamedTuple

SUBSTEP = 0.001  # [s] integration step; a firmware profile runs at about this rate too


class Limits(NamedTuple):
    """Speed [ticks/s] and acceleration [ticks/s²] caps of one move; ``math.inf`` = no cap."""

    velocity: float
    acceleration: float = math.inf


class State(NamedTuple):
    position: float  # [ticks]
    velocity: float = 0.0  # [ticks/s]
    acceleration: float = 0.0  # [ticks/s²], of the last step

    @property
    def at_rest(self) -> bool:
        return self.velocity == 0.0


def time_based_limits(distance: float, total_ms: int, accel_ms: int, fallback: Limits) -> Limits:
    """Caps that make a move of ``distance`` [ticks] last ``total_ms`` with ``accel_ms`` ramps.

    This is Drive Mode bit 2: Profile Velocity is the move's time and Profile Acceleration the
    ramp time [ms]; the ramp is at most half the move. ``total_ms`` 0 means no profile.
    """
    if total_ms <= 0:
        return fallback
    total = total_ms / 1000.0
    ramp = min(accel_ms, total_ms // 2) / 1000.0
    distance = abs(distance)
    if ramp <= 0:
        return Limits(max(distance / total, 1e-9))
    peak = distance / (total - ramp)
    return Limits(max(peak, 1e-9), max(peak / ramp, 1e-9))


def step_position(state: State, target: float, limits: Limits, dt: float) -> State:
    """Advance ``state`` by ``dt`` [s] toward ``target`` [ticks]; lands exactly on the target."""
    d = target - state.position
    if d == 0.0 and state.velocity == 0.0:
        return State(state.position)
    vmax, amax = limits.velocity, limits.acceleration
    if math.isinf(amax):
        want = math.copysign(min(vmax, abs(d) / dt), d)
        v = want
    else:
        # braking distance below the target: aim for the speed that stops on it
        want = math.copysign(min(vmax, math.sqrt(2.0 * amax * abs(d))), d)
        dv = max(-amax * dt, min(amax * dt, want - state.velocity))
        v = state.velocity + dv
    position = state.position + v * dt
    if (target - position) * d <= 0.0 or abs(target - position) < 1e-6:
        return State(target, 0.0, 0.0)
    return State(position, v, (v - state.velocity) / dt)


def step_velocity(state: State, target_velocity: float, limits: Limits, dt: float) -> State:
    """Velocity mode: ramp the speed toward ``target_velocity`` [ticks/s] at the acceleration cap."""
    want = max(-limits.velocity, min(limits.velocity, target_velocity))
    if math.isinf(limits.acceleration):
        v = want
    else:
        step = limits.acceleration * dt
        v = state.velocity + max(-step, min(step, want - state.velocity))
    return State(state.position + v * dt, v, (v - state.velocity) / dt)
