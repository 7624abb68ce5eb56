"""What a simulated servo does between transactions: move, heat up, watch the bus.

Works on a :class:`~robopose.sim.servo.SimServo` from outside so the register logic and the
physical model stay in separate modules. Units: ticks, seconds, °C, volts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from robopose.sim import motion
from robopose.sim.status import HardwareError

if TYPE_CHECKING:
    from robopose.sim.servo import SimServo

VELOCITY_UNIT = 0.229 / 60.0 * 4096  # [ticks/s] per 0.229 rpm
ACCEL_UNIT = 214.577 / 3600.0 * 4096  # [ticks/s²] per 214.577 rev/min²
AX_SPEED_UNIT = 0.111 / 60.0 * 1023 * 360 / 300  # [ticks/s] per 0.111 rpm
AMBIENT = 25.0  # [°C]
HEAT_TIME = 600.0  # [s] thermal time constant of the motor
HEAT_STEP = 0.05  # [s] temperature integration step
REFERENCE_ACCEL = 20_000.0  # [ticks/s²] that takes about a quarter of the stall torque


def rated_speed(servo: SimServo) -> float:
    """The model's no-load speed [ticks/s]."""
    return servo.model.max_speed / servo.model.rad_per_tick


def velocity_limits(servo: SimServo) -> motion.Limits:
    """The caps of a velocity-based profile from the registers (0 = no profile cap)."""
    top = rated_speed(servo)
    if servo.is_ax:
        speed = servo.get("Moving Speed") & 0x3FF
        return motion.Limits(min(top, speed * AX_SPEED_UNIT) if speed else top)
    limit = servo.get("Velocity Limit") * VELOCITY_UNIT
    top = min(top, limit) if limit > 0 else top
    velocity = servo.get("Profile Velocity") * VELOCITY_UNIT
    accel = servo.get("Profile Acceleration") * ACCEL_UNIT
    return motion.Limits(min(top, velocity) if velocity else top, accel if accel else math.inf)


def plan_move(servo: SimServo) -> motion.Limits | None:
    """Caps for the move a new Goal Position starts; ``None``: follow the registers live."""
    if servo.is_ax or not servo.get("Drive Mode") & 0b100:
        return None
    target = servo.shaft_from_present(servo.get("Goal Position"))
    return motion.time_based_limits(
        target - servo.shaft, servo.get("Profile Velocity"), servo.get("Profile Acceleration"),
        velocity_limits(servo),
    )


def _mode(servo: SimServo) -> int:
    if servo.is_ax:
        wheel = servo.get("CW Angle Limit") == 0 and servo.get("CCW Angle Limit") == 0
        return 1 if wheel else 3
    return servo.get("Operating Mode")


POSITION_MODES = (3, 4, 5)


@dataclass(frozen=True, slots=True)
class Inputs:
    """What the registers say about motion, apart from Goal Position (read at every step).

    ``mode`` 0 means the shaft holds (torque off, or current control with no load to act on);
    ``speed`` is the commanded speed of velocity and PWM modes [ticks/s].
    """

    mode: int
    limits: motion.Limits
    speed: float
    watchdog: int  # [20 ms units], 0 = off
    heat_limit: int  # [°C]
    volts: range  # [0.1 V]
    threshold: float  # Moving Threshold [ticks/s]
    profiled: bool  # a profile with acceleration ramps is in force
    pwm_limit: int
    current_limit: int
    goal_range: range  # Goal Position values a write may carry [ticks]
    goals_blocked: bool  # the Bus Watchdog fired: goal writes are refused
    time_based: bool  # Drive Mode bit 2: Profile Velocity/Acceleration are times [ms]


def _speed(servo: SimServo, mode: int) -> float:
    if mode == 1 and servo.is_ax:
        raw = servo.get("Moving Speed")
        return (raw & 0x3FF) * AX_SPEED_UNIT * (-1 if raw & 0x400 else 1)
    if mode == 1:
        return servo.get("Goal Velocity") * VELOCITY_UNIT * servo.direction()
    if mode == 16:
        share = servo.get("Goal PWM") / max(1, servo.get("PWM Limit"))
        return share * rated_speed(servo) * servo.direction()
    return 0.0


def inputs(servo: SimServo) -> Inputs:
    """The servo's :class:`Inputs`, recomputed only when a host-written item other than Goal
    Position changed, or a new time-based move was planned."""
    key = (servo.version, servo.move_limits)
    cached = servo.inputs_cache
    if cached is not None and cached[0] == key:
        return cached[1]
    mode = _mode(servo) if servo.torque else 0
    if mode not in (*POSITION_MODES, 1, 16):
        mode = 0
    limits = servo.move_limits or velocity_limits(servo)
    if mode == 16:
        limits = motion.Limits(rated_speed(servo))
    ax = servo.is_ax
    value = Inputs(
        mode=mode, limits=limits, speed=_speed(servo, mode),
        watchdog=0 if ax or not servo.torque else max(0, servo.get("Bus Watchdog")),
        heat_limit=servo.get("Temperature Limit"),
        volts=range(servo.get("Min Voltage Limit"), servo.get("Max Voltage Limit") + 1),
        threshold=0.0 if ax else servo.get("Moving Threshold") * VELOCITY_UNIT,
        profiled=bool(servo.move_limits) or (not ax and servo.get("Profile Acceleration") > 0),
        pwm_limit=0 if ax else servo.get("PWM Limit"),
        current_limit=servo.get("Current Limit") if servo.has("Current Limit") else 0,
        goal_range=_goal_range(servo),
        goals_blocked=not ax and servo.get("Bus Watchdog") < 0,
        time_based=not ax and bool(servo.get("Drive Mode") & 0b100),
    )
    servo.inputs_cache = (key, value)
    return value


def _goal_range(servo: SimServo) -> range:
    if servo.is_ax:
        low, high = servo.get("CW Angle Limit"), servo.get("CCW Angle Limit")
        return range(0, 1024) if low == high == 0 else range(low, high + 1)
    if servo.get("Operating Mode") == 3:
        return range(servo.get("Min Position Limit"), servo.get("Max Position Limit") + 1)
    item = servo.table["Goal Position"]
    return range(item.low, item.high + 1)


def _target(servo: SimServo) -> float:
    return servo.shaft_from_present(servo.get("Goal Position"))


def settled(servo: SimServo, given: Inputs) -> bool:
    state = servo.state
    if given.mode in POSITION_MODES:
        return state.velocity == 0.0 and servo.shaft == _target(servo)
    return state.velocity == given.speed == 0.0 or (given.mode == 0 and state.velocity == 0.0)


def advance(servo: SimServo, t: float) -> None:
    """Integrate ``servo`` from its own time up to ``t`` [s]."""
    if servo.time >= t:
        return
    given = inputs(servo)
    if given.mode == 0 and not servo.state.at_rest:
        servo.state = motion.State(servo.shaft)
    deadline = servo.last_contact + given.watchdog * 0.020 if given.watchdog else None
    target = _target(servo) if given.mode in POSITION_MODES else given.speed
    if deadline is None and servo.state.velocity == 0.0 and (
            servo.shaft == target if given.mode in POSITION_MODES else target == 0.0):
        # at rest and nothing to do: only the temperature moves on (the common case)
        _heat(servo, t - servo.time, given.heat_limit)
        servo.time = t
        if given.mode and not servo.torque:
            servo.stale = True
            return
        if round(servo.supply_voltage * 10) not in given.volts:
            servo.trip(HardwareError.INPUT_VOLTAGE)
        servo.stale = True
        return
    while servo.time < t:
        if deadline is not None and deadline <= servo.time:
            # the host went quiet: stop where it is and refuse goals until Bus Watchdog := 0
            servo.set("Bus Watchdog", -1)
            servo.set("Goal Position", servo.present_from_shaft(servo.shaft))
            servo.move_limits = None
            servo.state = motion.State(servo.shaft)
            given, deadline = inputs(servo), None
            target = _target(servo)
            continue
        end = t if deadline is None else min(t, deadline)
        if settled(servo, given):
            dt = end - servo.time
        else:
            # without an acceleration cap one step of any length is exact (constant speed)
            dt = end - servo.time
            if given.limits.acceleration != math.inf:
                dt = min(motion.SUBSTEP, dt)
            if given.mode in POSITION_MODES:
                servo.state = motion.step_position(servo.state, target, given.limits, dt)
            else:
                servo.state = motion.step_velocity(servo.state, target, given.limits, dt)
            servo.shaft = servo.state.position
        _heat(servo, dt, given.heat_limit)
        servo.time += dt
        if given.mode and not servo.torque:  # tripped while moving
            given = inputs(servo)
    if round(servo.supply_voltage * 10) not in given.volts:
        servo.trip(HardwareError.INPUT_VOLTAGE)
    servo.stale = True


def effort(servo: SimServo) -> float:
    """Share of stall torque in use, signed (−1..1): friction while moving plus acceleration."""
    if not servo.torque:
        return 0.0
    state = servo.state
    moving = math.copysign(0.08, state.velocity) if state.velocity else 0.0
    accel = 0.25 * state.acceleration / REFERENCE_ACCEL
    return max(-1.0, min(1.0, 0.02 + moving + accel))


def _heat(servo: SimServo, dt: float, limit: int) -> None:
    # minutes of time constant: integrating every 50 ms is plenty, and cheap
    servo.heat_debt += dt
    if servo.heat_debt >= HEAT_STEP:
        dt, servo.heat_debt = servo.heat_debt, 0.0
        rise = 45.0 * abs(effort(servo)) + (3.0 if servo.torque else 0.0)
        target = AMBIENT + rise
        servo.temperature += (target - servo.temperature) * (1.0 - math.exp(-dt / HEAT_TIME))
    if servo.temperature > limit:
        servo.trip(HardwareError.OVERHEATING)
