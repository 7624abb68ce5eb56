"""The items a simulated servo produces itself (Present Position, Moving, load, ...), written
into its register image from the physical state in one pass per run of adjacent items."""

from __future__ import annotations

import struct
from typing import TYPE_CHECKING

from robopose.sim.physics import AX_SPEED_UNIT, VELOCITY_UNIT, effort, inputs, settled
from robopose.sim.tables import ControlTable

if TYPE_CHECKING:
    from robopose.sim.servo import SimServo

PUBLISHED = ("Realtime Tick", "Moving", "Moving Status", "Present PWM", "Present Load",
             "Present Current", "Present Speed", "Present Velocity", "Present Position",
             "Velocity Trajectory", "Position Trajectory", "Present Input Voltage",
             "Present Voltage", "Present Temperature")
_CODES = {1: "B", 2: "H", 4: "I"}


Run = tuple[int, struct.Struct, tuple[str, ...], tuple[int, ...]]


def writer(table: ControlTable) -> tuple[Run, ...]:
    """Structs that write the published items of ``table``, one per run of adjacent items (so
    items between runs, such as the AX-12A's Registered, are left alone): start address,
    struct, item names and masks in address order."""
    items = sorted((table[n] for n in PUBLISHED if n in table), key=lambda i: i.address)
    runs: list[list] = []
    for item in items:
        if runs and runs[-1][-1].end == item.address:
            runs[-1].append(item)
        else:
            runs.append([item])
    return tuple(
        (run[0].address, struct.Struct("<" + "".join(_CODES[i.size] for i in run)),
         tuple(i.name for i in run), tuple((1 << (8 * i.size)) - 1 for i in run))
        for run in runs
    )


def publish(servo: SimServo) -> None:
    """Write the servo-produced items from the physical state into the register image."""
    servo.stale = False
    if servo._writer is None:
        servo._writer = writer(servo.table)
    # the published items depend on the physical state and the host-written items; when
    # none changed only the tick moves on
    key = (servo.shaft, servo.state, round(servo.temperature), servo.supply_voltage,
           servo.version, bytes(servo.image[servo.goal_slot]))
    values = servo._published_values
    tick = round(servo.time * 1000) % 32768
    if key != servo._published or values is None:
        servo._published = key
        values = _published(servo)
        servo._published_values = values
    values["Realtime Tick"] = tick
    for start, packer, names, masks in servo._writer:
        packer.pack_into(servo.image, start, *(values[n] & m for n, m in zip(names, masks)))


def _published(servo: SimServo) -> dict[str, int]:
    given = inputs(servo)
    present = servo.present_from_shaft(servo.shaft)
    push = effort(servo)
    velocity = servo.state.velocity * servo.direction()
    moving = not settled(servo, given)
    volts = max(0, round(servo.supply_voltage * 10 - 3 * abs(push)))
    values = {"Present Position": present, "Present Temperature": round(servo.temperature),
              "Moving": int(moving), "Realtime Tick": 0}
    if servo.is_ax:
        values.update({"Present Speed": _ax_signed(velocity / AX_SPEED_UNIT),
                       "Present Load": _ax_signed(push * 1023), "Present Voltage": volts})
        return values
    goal = servo.get("Goal Position")
    in_position = abs(goal - present) <= max(1, given.threshold / 100)
    profile = 0b11 if given.profiled else 0b01
    status = (int(in_position) | (int(moving) << 1) | (profile << 4)) if servo.torque else 0
    load = round(push * 0.7 * given.current_limit) if given.current_limit else round(push * 1000)
    values.update({
        "Present Velocity": round(velocity / VELOCITY_UNIT), "Present Input Voltage": volts,
        "Present PWM": round(push * given.pwm_limit), "Present Load": load,
        "Present Current": load, "Velocity Trajectory": round(velocity / VELOCITY_UNIT),
        "Position Trajectory": goal if moving else present, "Moving Status": status,
    })
    return values


def _ax_signed(value: float) -> int:
    """AX encoding: magnitude in bits 0–9, bit 10 set for the clockwise (negative) direction."""
    magnitude = min(1023, round(abs(value)))
    return magnitude | (0x400 if value < 0 else 0)
