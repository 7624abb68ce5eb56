"""Protocol 2.0 instructions: what the servos on the bus do with one packet and what they answer.

Returns the answers in the order they go on the wire; the bus adds timing and faults.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import NamedTuple

from robopose.sim import codec2
from robopose.sim.servo import SimServo
from robopose.sim.status import ALERT, Result

PING, READ, WRITE, REG_WRITE, ACTION, FACTORY_RESET, REBOOT, CLEAR = (
    0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x08, 0x10)
SYNC_READ, SYNC_WRITE, FAST_SYNC_READ = 0x82, 0x83, 0x8A
BULK_READ, BULK_WRITE, FAST_BULK_READ = 0x92, 0x93, 0x9A
CLEAR_MULTI_TURN = bytes((0x01, 0x44, 0x58, 0x4C, 0x22))


class Answer(NamedTuple):
    """One status packet (or, for fast reads, one servo's share of the joint packet)."""

    servo: SimServo
    data: bytes
    follows: bool = False  # continues the previous answer without a Return Delay Time


def _u16(data: bytes, at: int) -> int:
    return data[at] | (data[at + 1] << 8)


def error_byte(servo: SimServo, result: Result) -> int:
    return int(result) | (ALERT if servo.hardware_error else 0)


def status(servo: SimServo, result: Result, params: bytes = b"", reply_id: int | None = None) -> Answer:
    sid = servo.id if reply_id is None else reply_id
    return Answer(servo, codec2.encode_status(sid, error_byte(servo, result), params))


def handle(servos: Sequence[SimServo], packet: codec2.Packet | codec2.BadPacket,
           now: float) -> list[Answer]:
    """Execute ``packet`` on the listening ``servos`` (already filtered by protocol and baud)."""
    by_id = {s.id: s for s in servos}
    if isinstance(packet, codec2.BadPacket):
        servo = by_id.get(packet.id)
        return [status(servo, Result.CRC)] if servo and servo.status_return_level == 2 else []
    inst, params, target = packet.instruction, packet.params, packet.id
    if target == codec2.BROADCAST_ID:
        for servo in servos:
            servo.last_contact = now
        return _broadcast(servos, by_id, inst, params, now)
    servo = by_id.get(target)
    if servo is None:
        return []
    servo.last_contact = now
    return _unicast(servo, inst, params)


def _unicast(servo: SimServo, inst: int, params: bytes) -> list[Answer]:
    srl = servo.status_return_level
    sid = servo.id
    if inst == PING:
        return [_ping(servo)]
    if inst == READ:
        if srl < 1:
            return []
        if len(params) != 4:
            return [status(servo, Result.DATA_LENGTH)]
        result, data = servo.read(_u16(params, 0), _u16(params, 2))
        return [status(servo, result, data)]
    if inst in (WRITE, REG_WRITE):
        if len(params) < 3:
            result = Result.DATA_LENGTH
        elif inst == WRITE:
            result = servo.write(_u16(params, 0), params[2:])
        else:
            result = servo.reg_write(_u16(params, 0), params[2:])
        return [status(servo, result, reply_id=sid)] if srl == 2 else []
    if inst == ACTION:
        result = servo.action()
        return [status(servo, result, reply_id=sid)] if srl == 2 else []
    if inst == FACTORY_RESET:
        if len(params) != 1:
            return [status(servo, Result.DATA_LENGTH)] if srl == 2 else []
        answer = status(servo, Result.OK)
        result = servo.factory_reset(params[0])
        if result is not Result.OK:
            answer = status(servo, result)
        return [answer] if srl == 2 else []
    if inst == REBOOT:
        answer = status(servo, Result.OK)
        servo.reboot()
        return [answer] if srl == 2 else []
    if inst == CLEAR:
        result = servo.clear_multi_turn() if params == CLEAR_MULTI_TURN else Result.DATA_RANGE
        return [status(servo, result)] if srl == 2 else []
    return [status(servo, Result.INSTRUCTION)] if srl == 2 else []


def _ping(servo: SimServo) -> Answer:
    number = servo.get("Model Number")
    body = bytes((number & 0xFF, number >> 8, servo.get("Firmware Version")))
    return status(servo, Result.OK, body)


def _read_answer(servo: SimServo | None, address: int, length: int) -> Answer | None:
    """One servo's own status packet in a Sync or Bulk Read: the data, or on a failed read
    (length 0, past the end of the table) the error without data, as a Read gets it."""
    if servo is None or servo.status_return_level < 1:
        return None
    result, data = servo.read(address, length)
    return status(servo, result, data)


def _first_places(reads: list[tuple[SimServo | None, int, int]]) -> list[tuple[SimServo | None, int, int]]:
    """A servo listed more than once answers at its first place only; later places are nobody's."""
    seen: set[int] = set()
    out: list[tuple[SimServo | None, int, int]] = []
    for servo, address, length in reads:
        if servo is not None and id(servo) in seen:
            servo = None
        elif servo is not None:
            seen.add(id(servo))
        out.append((servo, address, length))
    return out


def _broadcast(servos: Sequence[SimServo], by_id: dict[int, SimServo], inst: int,
               params: bytes, now: float) -> list[Answer]:
    if inst == PING:
        return [_ping(s) for s in sorted(servos, key=lambda s: s.id)]
    if inst in (WRITE, REG_WRITE) and len(params) >= 3:
        for servo in servos:
            (servo.write if inst == WRITE else servo.reg_write)(_u16(params, 0), params[2:])
    elif inst == ACTION:
        for servo in servos:
            servo.action()
    elif inst == REBOOT:
        for servo in servos:
            servo.reboot()
    elif inst == FACTORY_RESET and len(params) == 1 and params[0] != 0xFF:
        for servo in servos:
            servo.factory_reset(params[0])
    elif inst in (SYNC_READ, FAST_SYNC_READ) and len(params) >= 4:
        address, length = _u16(params, 0), _u16(params, 2)
        reads = _first_places([(by_id.get(i), address, length) for i in params[4:]])
        return _fast(reads) if inst == FAST_SYNC_READ else _reads(reads)
    elif inst in (BULK_READ, FAST_BULK_READ):
        blocks = [params[i:i + 5] for i in range(0, len(params) - len(params) % 5, 5)]
        reads = _first_places([(by_id.get(b[0]), _u16(b, 1), _u16(b, 3)) for b in blocks])
        return _fast(reads) if inst == FAST_BULK_READ else _reads(reads)
    elif inst == SYNC_WRITE and len(params) >= 4:
        address, length = _u16(params, 0), _u16(params, 2)
        for at in range(4, len(params) - length, length + 1):
            addressed = by_id.get(params[at])
            if addressed is not None:
                addressed.write(address, params[at + 1:at + 1 + length])
    elif inst == BULK_WRITE:
        at = 0
        while at + 5 <= len(params):
            length = _u16(params, at + 3)
            addressed = by_id.get(params[at])
            if addressed is not None and length:
                addressed.write(_u16(params, at + 1), params[at + 5:at + 5 + length])
            at += 5 + length
    return []


def _reads(reads: Iterable[tuple[SimServo | None, int, int]]) -> list[Answer]:
    answers = [_read_answer(servo, address, length) for servo, address, length in reads]
    return [a for a in answers if a is not None]


def _fast(reads: list[tuple[SimServo | None, int, int]]) -> list[Answer]:
    """The joint reply of Fast Sync/Bulk Read: one packet from ID 0xFE, ``ERR ID data CRC`` per
    servo, unstuffed; each inner CRC covers the packet so far and the last one is the packet's.

    Every share has the size the request gives it, since each servo works out from the list
    where its share starts: a servo whose read fails (length 0, past the end of its table)
    fills its share with its error and zeros. A silent servo, and a servo asked for more bytes
    than its whole control table holds (it has nothing to fill the share with), leave the
    packet cut short where that share would start. A reply whose LEN would not fit its 16 bits
    is not sent at all.
    """
    total = 8 + sum(length + 4 for _, _, length in reads)
    if total - 7 > 0xFFFF:
        return []
    shares: list[tuple[SimServo, int, bytes]] = []
    for servo, address, length in reads:
        if servo is None or servo.status_return_level < 1 or length > servo.table.size:
            break
        result, data = servo.read(address, length)
        shares.append((servo, error_byte(servo, result), data if result is Result.OK else bytes(length)))
    packet = bytearray(codec2.PREFIX + bytes((codec2.BROADCAST_ID, (total - 7) & 0xFF,
                                              (total - 7) >> 8, codec2.STATUS)))
    answers: list[Answer] = []
    for servo, err, data in shares:
        start = len(packet)
        packet += bytes((err, servo.id)) + data
        crc = codec2.crc16(packet)
        packet += bytes((crc & 0xFF, crc >> 8))
        answers.append(Answer(servo, bytes(packet[start:] if answers else packet), bool(answers)))
    return answers
