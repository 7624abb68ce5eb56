"""What a simulated servo does between transactions: move, heat up, watch the bus.

Works on a :class:`~robopose.sim.servo.SimServo` from outside so the register logic and the
physical model stay in separate modules. Units: ticks, seconds, °C, volts.
"""

from __future__ import annotations

import math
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
    target = servo._shaft_from_present(servo.get("Goal Position"))
    return motion.time_based_limits(
        target - servo.shaft, servo.get("Profile Velocity"), servo.get("Profile Acceleration"),
        velocity_limits(servo),
    )


def _mode(servo: SimServo) -> int:
    if servo.is_ax:
        wheel = servo.get("CW Angle Limit") == 0 and servo.get("CCW Angle Limit") == 0
        return 1 if wheel else 3
    return servo.get("Operating Mode")


def _step(servo: SimServo, dt: float) -> None:
    if not servo.torque:
        servo.state = motion.State(servo.shaft)
        return
    mode = _mode(servo)
    limits = servo._move_limits or velocity_limits(servo)
    if mode in (3, 4, 5):
        target = servo._shaft_from_present(servo.get("Goal Position"))
        servo.state = motion.step_position(servo.state, target, limits, dt)
    elif mode == 1:
        if servo.is_ax:
            raw = servo.get("Moving Speed")
            speed = (raw & 0x3FF) * AX_SPEED_UNIT * (-1 if raw & 0x400 else 1)
        else:
            speed = servo.get("Goal Velocity") * VELOCITY_UNIT * servo._direction()
        servo.state = motion.step_velocity(servo.state, speed, limits, dt)
    elif mode == 16:
        share = servo.get("Goal PWM") / max(1, servo.get("PWM Limit"))
        speed = share * rated_speed(servo) * servo._direction()
        servo.state = motion.step_velocity(servo.state, speed, motion.Limits(rated_speed(servo)), dt)
    else:  # current control: no load model to act against, so the shaft holds
        servo.state = motion.State(servo.shaft)
    servo.shaft = servo.state.position


def _watchdog_deadline(servo: SimServo) -> float | None:
    if servo.is_ax or not servo.torque:
        return None
    units = servo.get("Bus Watchdog")
    return servo.last_contact + units * 0.020 if units > 0 else None


def advance(servo: SimServo, t: float) -> None:
    """Integrate ``servo`` from its own time up to ``t`` [s]."""
    while servo.time < t:
        deadline = _watchdog_deadline(servo)
        if deadline is not None and deadline <= servo.time:
            # the host went quiet: stop where it is and refuse goals until Bus Watchdog := 0
            servo.set("Bus Watchdog", -1)
            servo.set("Goal Position", servo._present_from_shaft(servo.shaft))
            servo._move_limits = None
            servo.state = motion.State(servo.shaft)
            continue
        end = t if deadline is None else min(t, deadline)
        idle = servo.state.at_rest and _at_goal(servo)
        dt = end - servo.time if idle else min(motion.SUBSTEP, end - servo.time)
        if not idle:
            _step(servo, dt)
        _heat(servo, dt)
        servo.time += dt
    _check_supply(servo)
    publish(servo)


def _at_goal(servo: SimServo) -> bool:
    if not servo.torque:
        return True
    mode = _mode(servo)
    if mode in (3, 4, 5):
        return servo._shaft_from_present(servo.get("Goal Position")) == servo.shaft
    if mode == 1:
        key = "Moving Speed" if servo.is_ax else "Goal Velocity"
        return servo.get(key) & (0x3FF if servo.is_ax else 0xFFFFFFFF) == 0
    if mode == 16:
        return servo.get("Goal PWM") == 0
    return True


def effort(servo: SimServo) -> float:
    """Share of stall torque in use, signed (−1..1): friction while moving plus acceleration."""
    if not servo.torque:
        return 0.0
    state = servo.state
    moving = math.copysign(0.08, state.velocity) if state.velocity else 0.0
    accel = 0.25 * state.acceleration / REFERENCE_ACCEL
    return max(-1.0, min(1.0, 0.02 + moving + accel))


def _heat(servo: SimServo, dt: float) -> None:
    rise = 45.0 * abs(effort(servo)) + (3.0 if servo.torque else 0.0)
    target = AMBIENT + rise
    servo.temperature += (target - servo.temperature) * (1.0 - math.exp(-dt / HEAT_TIME))
    if servo.temperature > servo.get("Temperature Limit"):
        servo.trip(HardwareError.OVERHEATING)


def _check_supply(servo: SimServo) -> None:
    volts = round(servo.supply_voltage * 10)
    if not servo.get("Min Voltage Limit") <= volts <= servo.get("Max Voltage Limit"):
        servo.trip(HardwareError.INPUT_VOLTAGE)


def publish(servo: SimServo) -> None:
    """Write the servo-produced items from the physical state into the register image."""
    present = servo._present_from_shaft(servo.shaft)
    push = effort(servo)
    velocity = servo.state.velocity * servo._direction()
    moving = not (servo.state.at_rest and _at_goal(servo))
    volts = max(0, round(servo.supply_voltage * 10 - 3 * abs(push)))
    servo.set("Present Position", present)
    servo.set("Present Temperature", round(servo.temperature))
    servo.set("Moving", int(moving))
    if servo.is_ax:
        servo.set("Present Speed", _ax_signed(velocity / AX_SPEED_UNIT))
        servo.set("Present Load", _ax_signed(push * 1023))
        servo.set("Present Voltage", volts)
        return
    servo.set("Realtime Tick", round(servo.time * 1000) % 32768)
    servo.set("Present Velocity", round(velocity / VELOCITY_UNIT))
    servo.set("Present Input Voltage", volts)
    servo.set("Present PWM", round(push * servo.get("PWM Limit")))
    if servo.has("Present Current"):
        servo.set("Present Current", round(push * 0.7 * servo.get("Current Limit")))
    else:
        servo.set("Present Load", round(push * 1000))
    servo.set("Velocity Trajectory", round(velocity / VELOCITY_UNIT))
    servo.set("Position Trajectory", servo.get("Goal Position") if moving else present)
    threshold = servo.get("Moving Threshold") * VELOCITY_UNIT
    in_position = abs(servo.get("Goal Position") - present) <= max(1, threshold / 100)
    profile = 0b11 if servo._move_limits or servo.get("Profile Acceleration") else 0b01
    status = (int(in_position) | (int(moving) << 1) | (profile << 4)) if servo.torque else 0
    servo.set("Moving Status", status)


def _ax_signed(value: float) -> int:
    """AX encoding: magnitude in bits 0–9, bit 10 set for the clockwise (negative) direction."""
    magnitude = min(1023, round(abs(value)))
    return magnitude | (0x400 if value < 0 else 0)
