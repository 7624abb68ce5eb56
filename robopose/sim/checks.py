"""The checks a host write must pass before a simulated servo stores any byte of it.

In order: every touched item covered completely (else Data Length), writable (else Access: read
only, unused address, EEPROM while torque is on or, on the AX-12A, while Lock is set), a legal
value (else Data Range), goals not blocked by the Bus Watchdog (Data Range) and Goal Position
inside the position limits in position mode (else Data Limit).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robopose.sim import physics
from robopose.sim.status import Result
from robopose.sim.tables import Access, Item

if TYPE_CHECKING:
    from robopose.sim.servo import SimServo

GOALS = ("Goal Position", "Goal Velocity", "Goal PWM", "Goal Current")


def check_write(servo: SimServo, address: int, data: bytes) -> tuple[Result, list[tuple[Item, int]]]:
    """Validate a write of ``data`` at ``address``: the result and the items and values it
    would store."""
    if address == servo.goal_slot.start and len(data) == servo._goal_item.size:
        # the write of every control cycle: Goal Position alone
        given = physics.inputs(servo)
        value = int.from_bytes(data, "little", signed=servo._goal_item.signed)
        if given.goals_blocked:
            return Result.DATA_RANGE, []
        if value not in given.goal_range:
            return (Result.DATA_RANGE if not servo._goal_item.accepts(value)
                    else Result.DATA_LIMIT), []
        return Result.OK, [(servo._goal_item, value)]
    if not data:
        return Result.DATA_LENGTH, []
    items = servo.table.items_in(address, len(data))
    if not items or address + len(data) > servo.table.size:
        return Result.ACCESS, []
    values: list[tuple[Item, int]] = []
    for item in items:
        if item.address < address or item.end > address + len(data):
            return Result.DATA_LENGTH, []
        if item.access is Access.R:
            return Result.ACCESS, []
        if item.eeprom and _eeprom_locked(servo):
            return Result.ACCESS, []
        offset = item.address - address
        value = item.decode(data[offset:offset + item.size])
        if not item.accepts(value):
            return Result.DATA_RANGE, []
        values.append((item, value))
    for item, value in values:
        if item.name in GOALS and _watchdog_tripped(servo):
            return Result.DATA_RANGE, []
        if item.name == "Goal Position" and not _goal_allowed(servo, value, values):
            return Result.DATA_LIMIT, []
    return Result.OK, values


def _eeprom_locked(servo: SimServo) -> bool:
    return servo.get("Lock") == 1 if servo.is_ax else servo.torque


def _watchdog_tripped(servo: SimServo) -> bool:
    return servo.has("Bus Watchdog") and servo.get("Bus Watchdog") < 0


def _goal_allowed(servo: SimServo, goal: int, values: list[tuple[Item, int]]) -> bool:
    if len(values) == 1 and not servo.is_ax:  # the usual case: a Goal Position alone
        if servo.image[servo._at["Operating Mode"]] != 3:
            return True
        return servo.get("Min Position Limit") <= goal <= servo.get("Max Position Limit")
    pending = {item.name: value for item, value in values}
    if servo.is_ax:
        low = pending.get("CW Angle Limit", servo.get("CW Angle Limit"))
        high = pending.get("CCW Angle Limit", servo.get("CCW Angle Limit"))
        return (low == 0 and high == 0) or low <= goal <= high
    if pending.get("Operating Mode", servo.get("Operating Mode")) != 3:
        return True
    low = pending.get("Min Position Limit", servo.get("Min Position Limit"))
    high = pending.get("Max Position Limit", servo.get("Max Position Limit"))
    return low <= goal <= high
