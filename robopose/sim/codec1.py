"""Protocol 1.0 framing (AX series): ``FF FF | ID | LEN | INST | params | CHK``.

LEN counts INST, params and the checksum (params + 2); CHK is the inverted low byte of the sum
of ID, LEN, INST and params. A status packet carries the error byte where the instruction goes.
There is no byte stuffing in Protocol 1.0.
"""

from __future__ import annotations

from typing import NamedTuple

HEADER = b"\xff\xff"
BROADCAST_ID = 0xFE
MAX_ID = 0xFD
MAX_PACKET = 250  # bytes, as in dynamixel-sdk's Protocol 1.0 handler

# Error bits of the status packet
VOLTAGE = 0x01
ANGLE_LIMIT = 0x02
OVERHEATING = 0x04
RANGE = 0x08
CHECKSUM = 0x10
OVERLOAD = 0x20
INSTRUCTION = 0x40


def checksum(body: bytes | bytearray) -> int:
    """``~(ID + LEN + INST + params) & 0xFF`` over ``body`` = ID..last param."""
    return (~sum(body)) & 0xFF


def frame(servo_id: int, first: int, params: bytes | bytearray = b"") -> bytes:
    body = bytes((servo_id & 0xFF, len(params) + 2, first & 0xFF)) + bytes(params)
    return HEADER + body + bytes((checksum(body),))


def encode_instruction(servo_id: int, instruction: int, params: bytes | bytearray = b"") -> bytes:
    return frame(servo_id, instruction, params)


def encode_status(servo_id: int, error: int, params: bytes | bytearray = b"") -> bytes:
    return frame(servo_id, error, params)


class Packet(NamedTuple):
    """A packet whose checksum matched. ``first`` is INST (instruction) or ERR (status)."""

    id: int
    first: int
    params: bytes
    raw: bytes

    @property
    def instruction(self) -> int:
        return self.first


class BadPacket(NamedTuple):
    """A framed packet with a wrong checksum; servo ``id`` answers with the checksum error bit."""

    id: int
    instruction: int
    raw: bytes


class Parser:
    """Byte stream → Protocol 1.0 packets; never raises, resynchronises on the next ``FF FF``."""

    def __init__(self) -> None:
        self._buffer = bytearray()

    @property
    def pending(self) -> int:
        return len(self._buffer)

    def drop_partial(self) -> None:
        self._buffer.clear()

    def feed(self, data: bytes | bytearray) -> list[Packet | BadPacket]:
        buf = self._buffer
        buf.extend(data)
        out: list[Packet | BadPacket] = []
        while True:
            start = buf.find(HEADER)
            if start < 0:
                del buf[: len(buf) - (1 if buf.endswith(b"\xff") else 0)]
                return out
            del buf[:start]
            # FF FF FF ...: the header is the last two FFs of the run
            while len(buf) >= 3 and buf[2] == 0xFF:
                del buf[0]
            if len(buf) < 4:
                return out
            length = buf[3]
            if length < 2 or length + 4 > MAX_PACKET:
                del buf[0]
                continue
            total = length + 4
            if len(buf) < total:
                return out
            raw = bytes(buf[:total])
            if checksum(raw[2:-1]) != raw[-1]:
                out.append(BadPacket(raw[2], raw[4], raw))
                del buf[0]
                continue
            del buf[:total]
            out.append(Packet(raw[2], raw[4], raw[5:-1], raw))
