"""Protocol 1.0 instructions (AX series): ping, read, write, reg write, action, reset, sync write.

The error byte is a bit set: the servo's hardware errors (input voltage, overheating, overload)
in every status, plus the bit that matches the instruction's result.
"""

from __future__ import annotations

from collections.abc import Sequence

from robopose.sim import codec1
from robopose.sim.dispatch2 import Answer
from robopose.sim.servo import SimServo
from robopose.sim.status import Result

PING, READ, WRITE, REG_WRITE, ACTION, RESET, SYNC_WRITE = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x83
STATUS_BYTES = 6  # FF FF ID LEN ERR ... CHK around the data of a status packet

RESULT_BITS = {
    Result.OK: 0,
    Result.RESULT_FAIL: codec1.INSTRUCTION,
    Result.INSTRUCTION: codec1.INSTRUCTION,
    Result.CRC: codec1.CHECKSUM,
    Result.DATA_RANGE: codec1.RANGE,
    Result.DATA_LENGTH: codec1.RANGE,
    Result.DATA_LIMIT: codec1.ANGLE_LIMIT,
    Result.ACCESS: codec1.RANGE,
}


def status(servo: SimServo, result: Result, params: bytes = b"", reply_id: int | None = None) -> Answer:
    error = RESULT_BITS[result] | (int(servo.hardware_error) & 0x25)
    sid = servo.id if reply_id is None else reply_id
    return Answer(servo, codec1.encode_status(sid, error, params))


def handle(servos: Sequence[SimServo], packet: codec1.Packet | codec1.BadPacket,
           now: float) -> list[Answer]:
    by_id = {s.id: s for s in servos}
    if isinstance(packet, codec1.BadPacket):
        servo = by_id.get(packet.id)
        return [status(servo, Result.CRC)] if servo and servo.status_return_level == 2 else []
    inst, params = packet.instruction, packet.params
    if packet.id == codec1.BROADCAST_ID:
        for servo in servos:
            servo.last_contact = now
        _broadcast(servos, by_id, inst, params)
        return []
    servo = by_id.get(packet.id)
    if servo is None:
        return []
    servo.last_contact = now
    srl, sid = servo.status_return_level, servo.id
    if inst == PING:
        return [status(servo, Result.OK)]
    if inst == READ:
        if srl < 1:
            return []
        if len(params) != 2:
            return [status(servo, Result.DATA_LENGTH)]
        if params[1] + STATUS_BYTES > codec1.MAX_PACKET:
            # an X-series servo on Protocol 1.0 has more table than one packet carries
            return [status(servo, Result.ACCESS)]
        result, data = servo.read(params[0], params[1])
        return [status(servo, result, data)]
    if inst in (WRITE, REG_WRITE):
        if len(params) < 2:
            result = Result.DATA_LENGTH
        elif inst == WRITE:
            result = servo.write(params[0], params[1:])
        else:
            result = servo.reg_write(params[0], params[1:])
    elif inst == ACTION:
        result = servo.action()
    elif inst == RESET:
        answer = status(servo, Result.OK)
        servo.factory_reset(0xFF)
        return [answer] if srl == 2 else []
    else:
        result = Result.INSTRUCTION
    return [status(servo, result, reply_id=sid)] if srl == 2 else []


def _broadcast(servos: Sequence[SimServo], by_id: dict[int, SimServo], inst: int,
               params: bytes) -> None:
    if inst in (WRITE, REG_WRITE) and len(params) >= 2:
        for servo in servos:
            (servo.write if inst == WRITE else servo.reg_write)(params[0], params[1:])
    elif inst == ACTION:
        for servo in servos:
            servo.action()
    elif inst == SYNC_WRITE and len(params) >= 2:
        address, length = params[0], params[1]
        for at in range(2, len(params) - length, length + 1):
            addressed = by_id.get(params[at])
            if addressed is not None:
                addressed.write(address, params[at + 1:at + 1 + length])
