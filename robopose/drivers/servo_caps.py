"""Servo-side caps: the joints' velocity (and acceleration) caps written into the servos' own
profile registers, so a burst of goals cannot move a joint faster than its cap even when the
host misbehaves.

- X series, velocity-based profile (Drive Mode bit 2 clear): Profile Velocity (112) in 0.229
  rev/min and Profile Acceleration (108) in 214.577 rev/min². A servo in the time-based profile
  (bit 2 set) takes those items as durations [ms], which bound no speed: streaming to it is
  refused, naming the servo, rather than converted.
- AX-12A: Moving Speed (32) in about 0.111 rev/min, where 0 would mean full speed: the value is
  never 0.

Each value is the cap rounded *up* to the register's unit (the host's own limiter holds the
exact cap; the servo must never slow a motion that is within it).

Profile Acceleration is written only when asked (``StreamOptions.servo_acceleration``): a
velocity-based profile decelerates to stop at every goal, so a servo profiled at the
acceleration cap itself trails a streamed motion by ``v² / 2a`` (0.25 rad at 2 rad/s and
8 rad/s², measured on the simulator), which distorts every multi-joint path. When asked, the
value is the larger of the cap and ``v_cap · rate / 2``, at which the servo trails by one
tick's step; the host's limiter and braking keep the acceleration cap itself.

Writes are Sync Writes read back before streaming starts; :func:`restore_servo_caps` puts back
what was there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from robopose.drivers.link import ArmLink
from robopose.drivers.registers import DRIVE_MODE_TIME_BASED, Register
from robopose.errors import BusError, ServoTimeout


@dataclass(frozen=True)
class ServoCaps:
    """What :func:`apply_servo_caps` wrote (``written``) and what it found (``previous``):
    per register, ``(id, value)`` pairs [register units]."""

    written: dict[Register, list[tuple[int, int]]] = field(default_factory=dict)
    previous: dict[Register, list[tuple[int, int]]] = field(default_factory=dict)

    def value(self, reg: Register, servo_id: int) -> int | None:
        return dict(self.written.get(reg, ())).get(servo_id)


def velocity_units(cap: float, ratio: float, unit_rpm: float, top: int) -> int:
    """Register units [``unit_rpm`` rev/min] for a joint cap ``cap`` [unit/s] on a servo
    turning ``ratio`` servo radians per joint unit: rounded up, at least 1, at most ``top``."""
    rpm = abs(cap * ratio) * 60.0 / (2.0 * math.pi)
    return max(1, min(top, math.ceil(rpm / unit_rpm - 1e-9)))


def acceleration_units(cap: float, velocity_cap: float, ratio: float, rate_hz: float,
                       unit_rpm2: float) -> int:
    """Register units [``unit_rpm2`` rev/min²] for a joint acceleration cap ``cap`` [unit/s²]:
    the larger of the cap and the deceleration that stops from ``velocity_cap`` within one step
    at ``rate_hz`` (see the module docstring), rounded up, at least 1."""
    need = max(cap, velocity_cap * rate_hz / 2.0) * abs(ratio)  # [rad/s²] at the servo
    rpm2 = need * 3600.0 / (2.0 * math.pi)
    return max(1, min(32767, math.ceil(rpm2 / unit_rpm2 - 1e-9)))


def _read_all(link: ArmLink, reg: Register, what: str) -> dict[int, int]:
    result = link.read_all(reg)
    if result.missing:
        servo = next(s for s in link.servos if s.id == result.missing[0])
        raise ServoTimeout(servo.id, f"reading {reg.name} of joint {servo.joint!r} {what}")
    return dict(result.values)


def apply_servo_caps(link: ArmLink, rate_hz: float, acceleration: bool = False) -> ServoCaps:
    """Write every servo's velocity cap (and, with ``acceleration``, its acceleration ceiling)
    into its profile registers and read them back; returns what was written and what was
    there. Raises :class:`BusError` naming the servo when one is in the time-based profile or a
    value does not take."""
    table = link.table
    if table.profile_velocity is None:
        return ServoCaps()
    if table.drive_mode is not None:
        modes = _read_all(link, table.drive_mode, "before writing its caps")
        timed = [s for s in link.servos if modes[s.id] & DRIVE_MODE_TIME_BASED]
        if timed:
            names = ", ".join(f"servo {s.id} (joint {s.joint!r})" for s in timed)
            raise BusError(f"{names}: Drive Mode bit 2 (time-based profile) is set, so Profile "
                           "Velocity is a duration and caps no speed; clear the bit (torque off) "
                           "or stream without servo-side caps (StreamOptions(servo_caps=False))")
    top = {s.id: table.velocity_units_max for s in link.servos}
    if table.velocity_limit is not None:
        limits = _read_all(link, table.velocity_limit, "before writing its caps")
        # A servo never turns faster than its Velocity Limit, and refuses a profile above it.
        top = {i: min(top[i], limits[i]) if limits[i] > 0 else top[i] for i in top}
    written: dict[Register, list[tuple[int, int]]] = {}
    written[table.profile_velocity] = [
        (s.id, velocity_units(s.spec.velocity_cap, s.spec.ratio, table.velocity_unit, top[s.id]))
        for s in link.servos]
    capped = [(s, cap) for s in link.servos if (cap := s.spec.max_acceleration) is not None]
    if acceleration and table.profile_acceleration is not None and capped:
        written[table.profile_acceleration] = [
            (s.id, acceleration_units(cap, s.spec.velocity_cap, s.spec.ratio, rate_hz,
                                      table.acceleration_unit)) for s, cap in capped]
    previous = {}
    for reg, values in written.items():
        found = _read_all(link, reg, "before writing its cap")
        previous[reg] = [(i, found[i]) for i, _ in values]
    for reg, values in written.items():
        link.sync_write_confirmed(reg, values, "servo-side caps not in force")
    return ServoCaps(written, previous)


def restore_servo_caps(link: ArmLink, caps: ServoCaps) -> None:
    """Write back the profile values :func:`apply_servo_caps` found, read back."""
    for reg, values in caps.previous.items():
        link.sync_write_confirmed(reg, values, "profile not restored")


def speed_caps(link: ArmLink, caps: ServoCaps) -> np.ndarray:
    """The fastest each joint may move [unit/s, link order]: its cap, or the servo's profile
    speed where that was written and is higher (it is the cap rounded up to the register's
    unit)."""
    table = link.table
    out = link.velocity_caps().astype(float)
    reg = table.profile_velocity
    if reg is None:
        return out
    for k, servo in enumerate(link.servos):
        units = caps.value(reg, servo.id)
        if units is not None:
            speed = units * table.velocity_unit * 2.0 * math.pi / 60.0 / abs(servo.spec.ratio)
            out[k] = max(out[k], speed)
    return out
