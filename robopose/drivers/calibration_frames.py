"""Moving a calibration between position frames: ``calibrate --adopt`` and ``--clear``.

A servo's Present Position depends on its Homing Offset and Drive Mode reverse bit (its
*frame*). Between two frames of one servo, at one physical position, the readings relate as
``P₂ = a·P₁ + b`` [ticks] with ``a = -1`` when the reverse bit differs and ``+1`` otherwise.
Rather than trust a formula for how the firmware composes offset and reverse, ``b`` is
measured: with torque off and the arm still, read, change the registers, read again.

A config's ``offset``/``direction`` (servo angle ``d·r·q + o`` at joint value ``q``) move from
frame 1 to frame 2 as ``d₂ = a·d₁`` and ``o₂ = a·o₁ + (a·z + b − z)·rad_per_tick`` (``z`` the
model's zero tick), so every joint value still names the same physical position.

- :func:`adopt` keeps the servo's registers and re-expresses the config (measured in the frame
  it recorded) in the servo's frame, recording the servo's registers and operating mode.
- :func:`clear` zeroes the registers (Homing Offset 0, reverse bit clear, read back) and
  re-expresses the config, read in the servo's frame, in the plain frame, so each joint still
  reads the angle it read through the servo's own calibration.

Both leave torque as it was (:class:`TorqueHold`); nothing is written to a Protocol 1.0 servo,
which has no such registers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from robopose.drivers.calibration_check import read_registers
from robopose.drivers.registers import DRIVE_MODE_REVERSE, RegisterTable, register_table
from robopose.drivers.servo_bus import ServoBus
from robopose.errors import BusError, ServoMismatch
from robopose.model import Arm, ServoSpec
from robopose.model.servo_models import MODELS_BY_NUMBER
from robopose.model.servo_registers import ServoRegisters

Frame = tuple[int, bool]  # (Homing Offset [ticks], reverse)
OFFSET_DECIMALS = 9  # [rad] written offsets are rounded to 1e-9 rad, far below a tick


@dataclass(frozen=True)
class SpecChange:
    """One servo's calibration before and after; :meth:`values` are the config keys to write."""

    before: ServoSpec
    after: ServoSpec

    @property
    def joint(self) -> str:
        return self.before.joint

    @property
    def changed(self) -> bool:
        return self.before != self.after

    def values(self) -> dict[str, object]:
        """``servos.JOINT.<key>`` → new value, for the keys that changed."""
        out: dict[str, object] = {}
        b, a = self.before, self.after
        if a.direction != b.direction:
            out["direction"] = a.direction
        if a.offset != b.offset:
            out["offset"] = a.offset
        if a.limits != b.limits and a.limits is not None:
            out["limits"] = list(a.limits)
        if a.registers != b.registers:
            r = a.registers
            regs: dict[str, object] = {"homing_offset": r.homing_offset, "reverse": r.reverse}
            if r.operating_mode is not None:
                regs["operating_mode"] = r.operating_mode
            out["registers"] = regs
        return out

    def describe(self) -> list[str]:
        """One line per changed key: ``joint2: offset 0 -> 0.0123 rad``."""
        b, a = self.before, self.after
        lines = []
        if a.offset != b.offset:
            lines.append(f"{self.joint}: offset {b.offset:.6g} -> {a.offset:.6g} rad")
        if a.direction != b.direction:
            lines.append(f"{self.joint}: direction {b.direction} -> {a.direction}")
        if a.limits != b.limits and a.limits is not None:
            old = "none" if b.limits is None else f"[{b.limits[0]:.4g}, {b.limits[1]:.4g}]"
            lines.append(f"{self.joint}: limits {old} -> [{a.limits[0]:.4g}, {a.limits[1]:.4g}]")
        if a.registers != b.registers:
            lines.append(f"{self.joint}: registers {b.registers.describe()} -> "
                         f"{a.registers.describe()}")
        return lines or [f"{self.joint}: unchanged"]


def reexpress(spec: ServoSpec, a: int, b: float) -> tuple[int, float]:
    """``spec``'s (direction, offset [rad]) in a frame where positions read ``a·P + b``."""
    model = spec.servo_model
    z, step = model.zero_tick, model.rad_per_tick
    offset = a * spec.offset + (a * z + b - z) * step
    return a * spec.direction, round(offset, OFFSET_DECIMALS)


class TorqueHold:
    """Torque off on ``ids`` for EEPROM writes and hand posing; :meth:`restore` turns it back
    on where it was on, Goal Position := Present Position first, so nothing jumps."""

    def __init__(self, bus: ServoBus, table: RegisterTable, ids: Sequence[int]) -> None:
        self.bus, self.table, self.ids = bus, table, list(ids)
        self.was_on = {i: bool(bus.read(i, table.torque_enable)) for i in self.ids}
        for i in self.ids:
            bus.write(i, table.torque_enable, 0)

    def restore(self) -> list[str]:
        """Torque back on where it was; returns a line per servo left limp and why."""
        problems = []
        for i in self.ids:
            if not self.was_on[i]:
                continue
            try:
                present = self.bus.read(i, self.table.present_position)
                self.bus.write(i, self.table.goal_position, present)
                self.bus.write(i, self.table.torque_enable, 1)
            except BusError as exc:
                problems.append(f"servo {i}: torque left off: {exc}")
        return problems


def connect_servos(arm: Arm, bus: ServoBus) -> RegisterTable:
    """Connect ``bus`` if it is not, ping every servo of ``arm`` and check its model (nothing
    else: the registers may be anything here); raises :class:`ServoMismatch` listing every
    problem."""
    if not bus.connected:
        bus.connect()
    found: list[tuple[int, str]] = []
    problems: list[str] = []
    for spec in sorted(arm.servos, key=lambda s: s.id):
        answer = bus.ping(spec.id)
        if answer is None:
            problems.append(f"id {spec.id} ({spec.model}, joint {spec.joint}): no reply")
            continue
        model = MODELS_BY_NUMBER.get(answer.model_number)
        name = model.name if model else f"model {answer.model_number}"
        found.append((spec.id, name))
        if answer.model_number != spec.servo_model.number:
            problems.append(f"id {spec.id} (joint {spec.joint}): expected {spec.model}, found {name}")
    if problems:
        raise ServoMismatch([(s.id, s.model) for s in arm.servos], found, problems)
    if not arm.servos:
        raise BusError(f"{arm.name} has no servos to calibrate")
    return register_table(arm.servos[0].servo_model)


def write_frame(bus: ServoBus, spec: ServoSpec, table: RegisterTable, frame: Frame) -> None:
    """Write Homing Offset and the reverse bit (Drive Mode's other bits kept), torque off, and
    read both back; :class:`BusError` names the servo when they did not take."""
    assert table.homing_offset is not None and table.drive_mode is not None
    homing, reverse = frame
    drive = bus.read(spec.id, table.drive_mode)
    bus.write(spec.id, table.homing_offset, homing)
    reverse_bit = DRIVE_MODE_REVERSE if reverse else 0
    bus.write(spec.id, table.drive_mode, (drive & ~DRIVE_MODE_REVERSE) | reverse_bit)
    back = read_registers(bus, spec.id, table)
    if back.frame != frame:
        raise BusError(f"servo {spec.id} (joint {spec.joint!r}): wrote Homing Offset {homing}, "
                       f"reverse {reverse}; read back {back.homing_offset}, {back.reverse}")


def _change_frame(bus: ServoBus, spec: ServoSpec, table: RegisterTable, start: Frame,
                  end: Frame) -> tuple[int, float]:
    """Put the servo in frame ``start``, read, put it in ``end``, read: returns (a, b) with
    P_end = a·P_start + b. Leaves the servo in ``end``."""
    current = read_registers(bus, spec.id, table).frame
    if current != start:
        write_frame(bus, spec, table, start)
    p_start = bus.read(spec.id, table.present_position)
    write_frame(bus, spec, table, end)
    p_end = bus.read(spec.id, table.present_position)
    a = -1 if start[1] != end[1] else 1
    return a, float(p_end - a * p_start)


def adopt(arm: Arm, bus: ServoBus) -> list[SpecChange]:
    """Take each servo's own calibration registers into the config: record them and express
    the config's offset/direction in the servo's frame. The servos keep their registers (they
    are briefly set to the config's recorded frame to measure the difference, then restored)."""

    def adopted(spec: ServoSpec, table: RegisterTable, found: ServoRegisters) -> ServoSpec:
        direction, offset = spec.direction, spec.offset
        if found.frame != spec.registers.frame:
            try:
                a, b = _change_frame(bus, spec, table, spec.registers.frame, found.frame)
            finally:
                if read_registers(bus, spec.id, table).frame != found.frame:
                    write_frame(bus, spec, table, found.frame)
            direction, offset = reexpress(spec, a, b)
        return replace(spec, direction=direction, offset=offset, registers=found.as_recorded())

    return _each_servo(arm, bus, adopted)


def clear(arm: Arm, bus: ServoBus) -> list[SpecChange]:
    """Zero every servo's Homing Offset and reverse bit (torque off, read back) and move their
    effect into the config's offset/direction, read in the servo's frame."""

    def cleared(spec: ServoSpec, table: RegisterTable, found: ServoRegisters) -> ServoSpec:
        direction, offset = spec.direction, spec.offset
        if found.frame != (0, False):
            a, b = _change_frame(bus, spec, table, found.frame, (0, False))
            direction, offset = reexpress(spec, a, b)
        registers = ServoRegisters(operating_mode=found.operating_mode).as_recorded()
        return replace(spec, direction=direction, offset=offset, registers=registers)

    return _each_servo(arm, bus, cleared)


def _each_servo(arm: Arm, bus: ServoBus,
                change: Callable[[ServoSpec, RegisterTable, ServoRegisters], ServoSpec]
                ) -> list[SpecChange]:
    """``change`` applied to every servo of ``arm`` that has calibration registers, with their
    torque held off meanwhile and restored after (whatever ``change`` raises); a servo without
    such registers (AX-12A) is left as it is."""
    table = connect_servos(arm, bus)
    changes = []
    hold = TorqueHold(bus, table, [s.id for s in arm.servos])
    try:
        for spec in arm.servos:
            found = read_registers(bus, spec.id, table)
            if table.homing_offset is None:
                changes.append(SpecChange(spec, spec))
                continue
            changes.append(SpecChange(spec, change(spec, table, found)))
    finally:
        hold.restore()
    return changes
