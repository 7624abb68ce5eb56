"""Control-table registers the driver uses, kept as data per servo family.

Addresses are from the ROBOTIS e-Manual (X series: XL430-W250, XM430-W350, XL330-M288 share
them; AX-12A is Protocol 1.0 with its own table). Only what the driver reads or writes is here.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntFlag

from robopose.model import ServoModel

POSITION_MODE = 3  # X series Operating Mode: position control
EXTENDED_POSITION_MODE = 4
CURRENT_POSITION_MODE = 5
POSITION_MODES = (POSITION_MODE, EXTENDED_POSITION_MODE, CURRENT_POSITION_MODE)
OPERATING_MODE_NAMES = {0: "current", 1: "velocity", 3: "position", 4: "extended position",
                        5: "current-based position", 16: "PWM"}
WATCHDOG_UNIT_S = 0.020  # Bus Watchdog counts in 20 ms steps
EXTENDED_RANGE = (-1_048_575, 1_048_575)  # Goal Position range in modes 4 and 5 [ticks]
DRIVE_MODE_REVERSE = 0x01  # X series Drive Mode bit 0: Present/Goal Position mirrored
DRIVE_MODE_TIME_BASED = 0x04  # X series Drive Mode bit 2: Profile Velocity/Acceleration in ms
WATCHDOG_TRIPPED = -1  # Bus Watchdog reads -1 (0xFF) once it stopped the servo


@dataclass(frozen=True)
class Register:
    """One control-table item: ``size`` bytes at ``address``; ``signed`` for two's complement."""

    name: str
    address: int
    size: int
    signed: bool = False

    def decode(self, raw: int) -> int:
        """An unsigned value as read by the SDK, sign-extended where the item is signed."""
        bits = 8 * self.size
        raw &= (1 << bits) - 1
        if self.signed and raw >> (bits - 1):
            return raw - (1 << bits)
        return raw

    def encode(self, value: int) -> bytes:
        return (int(value) & ((1 << (8 * self.size)) - 1)).to_bytes(self.size, "little")


@dataclass(frozen=True)
class RegisterTable:
    """The registers of one servo family. ``None`` where the family has no such item."""

    family: str
    protocol: int
    model_number: Register
    firmware: Register
    baud_rate: Register
    return_delay: Register
    operating_mode: Register | None
    min_position: Register
    max_position: Register
    torque_enable: Register
    hardware_error: Register | None
    bus_watchdog: Register | None
    goal_position: Register
    present_position: Register
    drive_mode: Register | None = None
    homing_offset: Register | None = None
    # Servo-side caps: the speed (and acceleration) of every move toward a new goal, in
    # ``velocity_unit`` [rev/min] (``acceleration_unit`` [rev/min²]) steps, 0 = no cap (on the
    # AX-12A, 0 = full speed); ``velocity_units_max`` is the largest value the item takes.
    profile_velocity: Register | None = None
    profile_acceleration: Register | None = None
    velocity_limit: Register | None = None
    velocity_unit: float = 0.0
    acceleration_unit: float = 0.0
    velocity_units_max: int = 0


X_SERIES = RegisterTable(
    family="X series",
    protocol=2,
    model_number=Register("Model Number", 0, 2),
    firmware=Register("Firmware Version", 6, 1),
    baud_rate=Register("Baud Rate", 8, 1),
    return_delay=Register("Return Delay Time", 9, 1),
    operating_mode=Register("Operating Mode", 11, 1),
    max_position=Register("Max Position Limit", 48, 4),
    min_position=Register("Min Position Limit", 52, 4),
    torque_enable=Register("Torque Enable", 64, 1),
    hardware_error=Register("Hardware Error Status", 70, 1),
    bus_watchdog=Register("Bus Watchdog", 98, 1, signed=True),
    goal_position=Register("Goal Position", 116, 4, signed=True),
    present_position=Register("Present Position", 132, 4, signed=True),
    drive_mode=Register("Drive Mode", 10, 1),
    homing_offset=Register("Homing Offset", 20, 4, signed=True),
    profile_velocity=Register("Profile Velocity", 112, 4),
    profile_acceleration=Register("Profile Acceleration", 108, 4),
    velocity_limit=Register("Velocity Limit", 44, 4),
    velocity_unit=0.229,
    acceleration_unit=214.577,
    velocity_units_max=32767,
)

AX_SERIES = RegisterTable(
    family="AX series",
    protocol=1,
    model_number=Register("Model Number", 0, 2),
    firmware=Register("Firmware Version", 2, 1),
    baud_rate=Register("Baud Rate", 4, 1),
    return_delay=Register("Return Delay Time", 5, 1),
    operating_mode=None,  # wheel mode is both angle limits at 0
    min_position=Register("CW Angle Limit", 6, 2),
    max_position=Register("CCW Angle Limit", 8, 2),
    torque_enable=Register("Torque Enable", 24, 1),
    hardware_error=None,  # Protocol 1.0 carries the error bits in every status packet
    bus_watchdog=None,
    goal_position=Register("Goal Position", 30, 2),
    present_position=Register("Present Position", 36, 2),
    profile_velocity=Register("Moving Speed", 32, 2),
    velocity_unit=0.111,
    velocity_units_max=1023,
)


def register_table(model: ServoModel) -> RegisterTable:
    """The register table of ``model`` (by protocol: 2.0 → X series, 1.0 → AX series)."""
    return X_SERIES if model.protocol == 2 else AX_SERIES


class XHardwareError(IntFlag):
    """X series Hardware Error Status (70) bits."""

    INPUT_VOLTAGE = 0x01
    OVERHEATING = 0x04
    MOTOR_ENCODER = 0x08
    ELECTRICAL_SHOCK = 0x10
    OVERLOAD = 0x20


class AxError(IntFlag):
    """Protocol 1.0 status error bits."""

    INPUT_VOLTAGE = 0x01
    ANGLE_LIMIT = 0x02
    OVERHEATING = 0x04
    RANGE = 0x08
    CHECKSUM = 0x10
    OVERLOAD = 0x20
    INSTRUCTION = 0x40


AX_HARDWARE = AxError.INPUT_VOLTAGE | AxError.OVERHEATING | AxError.OVERLOAD
P2_ALERT = 0x80
P2_ERRORS = {1: "Result Fail", 2: "Instruction Error", 3: "CRC Error", 4: "Data Range Error",
             5: "Data Length Error", 6: "Data Limit Error", 7: "Access Error"}


def _flag_names(flags: IntFlag, enum: type[IntFlag]) -> tuple[str, ...]:
    names = [(m.name or "").lower().replace("_", " ") for m in enum if m & flags]
    unknown = int(flags) & ~sum(int(m) for m in enum)
    if unknown:
        names.append(f"unknown bits 0x{unknown:02X}")
    return tuple(names)


def hardware_error_names(protocol: int, bits: int) -> tuple[str, ...]:
    """Decode hardware error bits: X series register 70 (protocol 2) or the Protocol 1.0
    status error byte (its hardware bits only)."""
    if protocol == 2:
        return _flag_names(XHardwareError(bits & 0xFF), XHardwareError)
    return _flag_names(AxError(bits & int(AX_HARDWARE)), AxError)


@dataclass(frozen=True)
class StatusError:
    """The error byte of a status packet (``raw``), interpreted: ``alert`` when a hardware
    error is present, ``command`` naming a rejected instruction (``None`` when accepted)."""

    alert: bool
    command: str | None
    raw: int = 0


def interpret_status(protocol: int, error: int) -> StatusError:
    """Split a status packet's error byte into the hardware alert and a command error."""
    if protocol == 2:
        number = error & 0x7F
        command = P2_ERRORS.get(number, f"error {number}") if number else None
        return StatusError(bool(error & P2_ALERT), command, error)
    command_bits = AxError(error & ~int(AX_HARDWARE) & 0x7F)
    command = ", ".join(_flag_names(command_bits, AxError)) if command_bits else None
    return StatusError(bool(error & int(AX_HARDWARE)), command, error)
