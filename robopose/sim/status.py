"""Result numbers and hardware-error bits shared by the servo model and the protocol front ends."""

from __future__ import annotations

from enum import IntEnum, IntFlag


class Result(IntEnum):
    """Protocol 2.0 error numbers (bits 0–6 of a status packet's error byte)."""

    OK = 0
    RESULT_FAIL = 1
    INSTRUCTION = 2
    CRC = 3
    DATA_RANGE = 4
    DATA_LENGTH = 5
    DATA_LIMIT = 6
    ACCESS = 7


ALERT = 0x80  # Protocol 2.0: a hardware error is present (see Hardware Error Status)


class HardwareError(IntFlag):
    """Hardware Error Status / Shutdown bits (X series). The AX-12A's error byte uses the same
    positions for input voltage, overheating and overload."""

    NONE = 0
    INPUT_VOLTAGE = 0x01
    OVERHEATING = 0x04
    MOTOR_ENCODER = 0x08
    ELECTRICAL_SHOCK = 0x10
    OVERLOAD = 0x20

    @classmethod
    def parse(cls, name: str) -> HardwareError:
        """``"overload"``, ``"overheating"``, ``"input-voltage"`` ... → the flag."""
        key = name.strip().upper().replace("-", "_").replace(" ", "_")
        if key in cls.__members__ and key != "NONE":
            return cls[key]
        known = ", ".join(m.lower().replace("_", "-") for m in cls.__members__ if m != "NONE")
        raise ValueError(f"unknown hardware error {name!r}; known: {known}")
