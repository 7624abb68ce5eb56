"""Faults the simulated bus can be told to produce, drawn from a seeded random generator."""

from __future__ import annotations

import random
from dataclasses import dataclass, field


@dataclass
class Faults:
    """What goes wrong on the bus.

    ``drop``: share of replies that never arrive (0..1); ``corrupt``: share of replies with one
    byte flipped, so the host sees a bad CRC/checksum; ``muted``: servo ID → bus time [s] from
    which that servo stops answering (it still obeys writes, like a servo with a broken TX line).
    """

    drop: float = 0.0
    corrupt: float = 0.0
    muted: dict[int, float] = field(default_factory=dict)
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("drop", "corrupt"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"faults.{name} must be a fraction 0..1, got {value!r}")
        self.rng = random.Random(self.seed)

    def is_muted(self, servo_id: int, now: float) -> bool:
        start = self.muted.get(servo_id)
        return start is not None and now >= start

    def mangle(self, reply: bytes) -> bytes | None:
        """The reply as it reaches the host: unchanged, ``None`` (dropped) or corrupted."""
        if self.drop and self.rng.random() < self.drop:
            return None
        if self.corrupt and self.rng.random() < self.corrupt and len(reply) > 4:
            index = self.rng.randrange(4, len(reply))
            flipped = bytearray(reply)
            flipped[index] ^= self.rng.randrange(1, 256)
            return bytes(flipped)
        return reply
