"""The connect check of a servo's own calibration registers against what the config recorded.

A config's ``offset`` and ``direction`` are measured in the position frame that the servo's
Homing Offset and Drive Mode reverse bit make (``servos.JOINT.registers``; none recorded means
0 and normal). When the servo holds the same values, the config's numbers mean what they were
measured to mean and the driver uses them as they are. When it holds others, every goal would be
shifted or mirrored without a word, so the connect check refuses, naming both values and the
command that reconciles them.
"""

from __future__ import annotations

from pathlib import Path

from robopose.drivers.registers import DRIVE_MODE_REVERSE, RegisterTable
from robopose.drivers.servo_bus import ServoBus
from robopose.model import ServoSpec
from robopose.model.servo_registers import OPERATING_MODES, ServoRegisters


def read_registers(bus: ServoBus, servo_id: int, table: RegisterTable,
                   mode: int | None = None) -> ServoRegisters:
    """The calibration registers servo ``servo_id`` holds now (``mode``: its Operating Mode when
    already read; a family without the registers reads as the default)."""
    if table.homing_offset is None or table.drive_mode is None or table.operating_mode is None:
        return ServoRegisters()
    homing = bus.read(servo_id, table.homing_offset)
    reverse = bool(bus.read(servo_id, table.drive_mode) & DRIVE_MODE_REVERSE)
    if mode is None:
        mode = bus.read(servo_id, table.operating_mode)
    return ServoRegisters(homing, reverse, mode if mode in OPERATING_MODES else None)


def fix_commands(config: Path | str | None, port: str, joint: str) -> str:
    """The two commands that reconcile a servo's registers with the config."""
    where = f"{config or 'CONFIG'} --port {port}"
    return (f"'robopose calibrate {where} --adopt' takes the servo's calibration into the config; "
            f"'robopose calibrate {where} --clear' zeroes the registers and moves their effect "
            f"into servos.{joint}.direction and .offset")


def calibration_problem(bus: ServoBus, spec: ServoSpec, table: RegisterTable, mode: int,
                        config: Path | str | None = None) -> str:
    """Why servo ``spec`` cannot be driven with the config's calibration, or ``''`` when its
    Homing Offset, reverse bit and (where recorded) operating mode are what the config recorded.
    ``mode`` is the Operating Mode already read; ``config`` names the file in the advice."""
    if table.homing_offset is None:
        return ""  # Protocol 1.0: nothing in the servo shifts its positions
    found = read_registers(bus, spec.id, table, mode)
    expected = spec.registers
    key = f"servos.{spec.joint}.registers"
    differences = []
    if found.homing_offset != expected.homing_offset:
        differences.append(f"Homing Offset is {found.homing_offset} ticks, the config expects "
                           f"{expected.homing_offset} ({key}.homing_offset)")
    if found.reverse != expected.reverse:
        state = ("has the reverse bit (0) set" if found.reverse else "has the reverse bit (0) clear")
        want = "set" if expected.reverse else "clear"
        differences.append(f"Drive Mode {state}, the config expects it {want} ({key}.reverse)")
    wanted_mode = expected.operating_mode
    if wanted_mode is not None and mode != wanted_mode:
        now = OPERATING_MODES.get(mode, f"mode {mode}")
        differences.append(f"operating mode is {now} ({mode}), the config was calibrated in "
                           f"{OPERATING_MODES[wanted_mode]} mode ({wanted_mode}) "
                           f"({key}.operating_mode)")
    if not differences:
        return ""
    return "; ".join(differences) + "; " + fix_commands(config, bus.port_name, spec.joint)

