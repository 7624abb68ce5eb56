"""Reading one servo's health for the hardware panel: temperature, load or current, errors.

These are read-only monitoring items the driver's register tables leave out (streaming needs
none of them). Addresses and units are from the ROBOTIS e-Manual of each model.
"""

from __future__ import annotations

from dataclasses import dataclass

from robopose.drivers import ArmLink, Register
from robopose.drivers.registers import hardware_error_names
from robopose.errors import BusError
from robopose.ui.hardware.state import ServoRow


@dataclass(frozen=True)
class HealthItems:
    """Where a model keeps its temperature [°C] and load/current, and the load's unit scale."""

    temperature: Register
    load: Register
    load_scale: float  # units of ``load_unit`` per raw step
    load_unit: str
    signed_magnitude: bool = False  # AX series: bit 10 is the direction, bits 0-9 the size


_X_TEMPERATURE = Register("Present Temperature", 146, 1)
_X_CURRENT = Register("Present Current", 126, 2, signed=True)
_X_LOAD = Register("Present Load", 126, 2, signed=True)

HEALTH: dict[str, HealthItems] = {
    "XM430-W350": HealthItems(_X_TEMPERATURE, _X_CURRENT, 2.69, "mA"),
    "XL330-M288": HealthItems(_X_TEMPERATURE, _X_CURRENT, 1.0, "mA"),
    "XL430-W250": HealthItems(_X_TEMPERATURE, _X_LOAD, 0.1, "%"),
    "AX-12A": HealthItems(Register("Present Temperature", 43, 1), Register("Present Load", 40, 2),
                          0.1, "%", signed_magnitude=True),
}


def _load_value(items: HealthItems, raw: int) -> float:
    if items.signed_magnitude:
        size = raw & 0x3FF
        return (-size if raw & 0x400 else size) * items.load_scale
    return raw * items.load_scale


def read_health(link: ArmLink, index: int, row: ServoRow) -> ServoRow:
    """``row`` (servo ``index`` in link order) with its temperature, load and hardware error
    read now; a servo that does not answer keeps its old figures and shows ``no reply``."""
    servo = link.servos[index]
    items = HEALTH.get(servo.model.name)
    try:
        errors: tuple[str, ...] = ()
        temperature = load = None
        if items is not None:
            temperature = float(link.read_register(servo.id, items.temperature))
            raw, status = link.read_register_status(servo.id, items.load)
            load = _load_value(items, raw)
            if servo.table.hardware_error is None:  # Protocol 1.0: bits in every status
                errors = hardware_error_names(1, status.raw)
        if servo.table.hardware_error is not None:
            errors = hardware_error_names(
                2, link.read_register(servo.id, servo.table.hardware_error))
        torque = bool(link.read_register(servo.id, servo.table.torque_enable))
    except BusError:
        return ServoRow(row.id, row.joint, row.model, row.position, row.temperature, row.load,
                        row.load_unit, ("no reply",), row.torque)
    unit = items.load_unit if items is not None else "%"
    return ServoRow(row.id, row.joint, row.model, row.position, temperature, load, unit, errors,
                    torque)


def initial_rows(link: ArmLink) -> tuple[ServoRow, ...]:
    """One row per connected servo, nothing read yet."""
    return tuple(ServoRow(s.id, s.joint, s.model.name,
                          load_unit=HEALTH[s.model.name].load_unit if s.model.name in HEALTH
                          else "%") for s in link.servos)
