"""Indirect addressing (X series): Indirect Data k stands for the byte at Indirect Address k.

A read of Indirect Data returns the target bytes; a write is carried out as writes of the
targets, grouped into runs of consecutive addresses, each passing the ordinary checks, so mapping
Goal Position's four bytes into Indirect Data and writing them moves the servo as a direct write
would. A write that mixes indirect data with other items, or points back into indirect data, is
refused with Access Error.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robopose.sim import checks
from robopose.sim.status import Result

if TYPE_CHECKING:
    from robopose.sim.servo import SimServo


def data_map(servo: SimServo) -> dict[int, int]:
    """Indirect Data address → address of its Indirect Address item."""
    found: dict[int, int] = {}
    for item in servo.table.items:
        if item.name.startswith("Indirect Data "):
            pointer = servo.table["Indirect Address " + item.name.rsplit(" ", 1)[1]]
            found[item.address] = pointer.address
    return found


def _target(servo: SimServo, data_address: int) -> int:
    pointer = servo.indirect[data_address]
    return servo.image[pointer] | (servo.image[pointer + 1] << 8)


def read(servo: SimServo, address: int, raw: bytes) -> bytes:
    """``raw`` (the image at ``address``) with each Indirect Data byte replaced by its target."""
    out = bytearray(raw)
    size = len(servo.image)
    for i in range(len(raw)):
        if address + i in servo.indirect:
            target = _target(servo, address + i)
            out[i] = servo.image[target] if target < size else 0
    return bytes(out)


def runs(servo: SimServo, address: int, data: bytes) -> tuple[Result, list[tuple[int, bytes]]]:
    """The target writes ``data`` at Indirect Data ``address`` stands for, as (address, bytes)
    runs, each already checked."""
    pieces: list[tuple[int, bytearray]] = []
    for i, byte in enumerate(data):
        if address + i not in servo.indirect:
            return Result.ACCESS, []
        target = _target(servo, address + i)
        if target in servo.indirect:
            return Result.ACCESS, []
        if pieces and pieces[-1][0] + len(pieces[-1][1]) == target:
            pieces[-1][1].append(byte)
        else:
            pieces.append((target, bytearray((byte,))))
    for start, chunk in pieces:
        result, _ = checks.check_write(servo, start, bytes(chunk))
        if result is not Result.OK:
            return result, []
    return Result.OK, [(start, bytes(chunk)) for start, chunk in pieces]
