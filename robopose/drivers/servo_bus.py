"""The interface the arm link needs of a bus of servos, and the values it returns.

:class:`ServoBus` is a :class:`typing.Protocol`: :class:`~robopose.drivers.link.ArmLink` (and
everything above it) is typed against it, and :class:`~robopose.drivers.bus.DynamixelBus`, the
bus with dynamixel-sdk behind it, implements it. Register values are plain integers [register
units]; every method that talks to servos raises a :class:`~robopose.errors.BusError` subclass
that names the servo and the register (:class:`~robopose.errors.PortLost` once the port is gone).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from robopose.drivers.registers import Register, StatusError
from robopose.errors import PortLost

__all__ = ["Ping", "ServoBus", "SyncResult"]


@dataclass(frozen=True)
class Ping:
    """A servo's answer to ping: its model number and firmware version."""

    id: int
    model_number: int
    firmware: int


@dataclass
class SyncResult:
    """What one group read returned: ``values`` by ID, the status ``errors`` byte by ID, the
    IDs with no valid reply (``missing``) and how many re-reads it took (``retries``)."""

    values: dict[int, int] = field(default_factory=dict)
    errors: dict[int, int] = field(default_factory=dict)
    missing: list[int] = field(default_factory=list)
    retries: int = 0


class ServoBus(Protocol):
    """One bus of servos speaking one ``protocol`` (1 or 2) at ``baudrate`` [bit/s].

    ``retries`` is how often a transaction is tried again before it fails; ``retry_count``
    counts the retries made so far. ``lost`` is the error that lost the port for good."""

    port_name: str
    baudrate: int
    protocol: int
    retries: int
    retry_count: int

    @property
    def connected(self) -> bool: ...

    @property
    def lost(self) -> PortLost | None: ...

    def connect(self) -> ServoBus:
        """Open the port; no servo is written."""
        ...

    def close(self) -> None:
        """Close the port (idempotent)."""
        ...

    def ping(self, servo_id: int) -> Ping | None:
        """The servo's model and firmware, ``None`` when it stays silent."""
        ...

    def read(self, servo_id: int, reg: Register) -> int:
        """One register of one servo."""
        ...

    def read_status(self, servo_id: int, reg: Register) -> tuple[int, StatusError]:
        """One register of one servo, with its status error byte interpreted."""
        ...

    def write(self, servo_id: int, reg: Register, value: int) -> StatusError:
        """One register of one servo, confirmed by its status."""
        ...

    def sync_write(self, reg: Register, values: Iterable[tuple[int, int]]) -> None:
        """One register of many servos, ``(id, value)`` pairs, in one transaction (no replies)."""
        ...

    def sync_read(self, reg: Register, ids: Sequence[int], *, fast: bool = False) -> SyncResult:
        """One register of many servos in one transaction, no retries."""
        ...

    def read_group(self, reg: Register, ids: Sequence[int], *, fast: bool = False,
                   retries: int | None = None) -> SyncResult:
        """A group read that re-reads the servos that did not answer (``retries``; default the
        bus's), counting each re-read in ``retry_count``."""
        ...
