"""The open port under a :class:`~robopose.drivers.bus.DynamixelBus`: dynamixel-sdk's port and
packet handlers, the bus lock, the port's loss, and receiving one checked status packet.

The bus and its :class:`~robopose.drivers.bus_groups.GroupTransactions` both transact through
one :class:`Wire`: :meth:`Wire.handles` gives the handlers (raising
:class:`~robopose.errors.PortLost` without I/O once the port is lost), every transaction holds
:attr:`Wire.lock` and ends with :meth:`Wire.done`, and :meth:`Wire.receive` takes a status
from the SDK's ``rxPacket`` (framing and CRC checked) and has
:func:`~robopose.drivers.replies.check_status` decide whether it is the reply asked for.
"""

from __future__ import annotations

import threading
from typing import TypeAlias

from dynamixel_sdk import (
    COMM_RX_TIMEOUT,
    COMM_SUCCESS,
    PacketHandler,
    Protocol1PacketHandler,
    Protocol2PacketHandler,
)

from robopose.drivers.port import UrlPortHandler
from robopose.drivers.replies import Shape, Status, check_status
from robopose.errors import BusError, PortLost

__all__ = ["Packets", "Wire"]

Packets: TypeAlias = "Protocol1PacketHandler | Protocol2PacketHandler"  # the SDK's packet handlers


class Wire:
    """The handlers of port ``port_name`` speaking ``protocol`` (1 or 2) once :meth:`open`."""

    def __init__(self, port_name: str, protocol: int) -> None:
        self.port_name = port_name
        self.protocol = protocol
        self.lock = threading.RLock()
        self.port: UrlPortHandler | None = None
        self.packets: Packets | None = None
        self._lost: PortLost | None = None

    @property
    def connected(self) -> bool:
        return self.port is not None

    @property
    def lost(self) -> PortLost | None:
        """The error that lost the port (it stays lost after :meth:`close`), or ``None``."""
        port = self.port
        if self._lost is None and port is not None and port.lost is not None:
            self._lost = port.lost
        return self._lost

    def open(self, port: UrlPortHandler) -> None:
        """Transact through ``port`` (already open) from now on."""
        self.port = port
        self.packets = PacketHandler(float(self.protocol))

    def close(self) -> None:
        """Close the port (idempotent; safe after the port was lost)."""
        self.lost  # noqa: B018 -- keeps a loss seen by the port handler past the close
        port, self.port = self.port, None
        if port is not None and port.ser is not None:
            port.closePort()

    def handles(self) -> tuple[UrlPortHandler, Packets]:
        """The port and packet handlers; raises :class:`PortLost` (no I/O) once the port was
        lost, :class:`BusError` before :meth:`open`."""
        lost = self.lost
        if lost is not None:
            raise PortLost(self.port_name, lost.detail)
        if self.port is None or self.packets is None:
            raise BusError(f"bus {self.port_name!r} is not connected; call connect() first")
        return self.port, self.packets

    def done(self) -> None:
        """End a transaction: the SDK's busy flag stays set when one is interrupted midway."""
        if self.port is not None:
            self.port.is_using = False

    def describe(self, result: int) -> str:
        """The SDK's words for a communication result."""
        return self.packets.getTxRxResult(result) if self.packets is not None else str(result)

    def receive(self, servo_id: int, size: int) -> tuple[int, Status | None]:
        """Receive ``servo_id``'s status to a request expecting ``size`` parameter bytes (the
        request already sent, the reply timeout set): ``(result, status)``, the status checked
        by :func:`~robopose.drivers.replies.check_status` (``None`` unless ``result`` is
        ``COMM_SUCCESS``). Well-formed statuses of other servos are skipped until the reply
        timeout."""
        port, ph = self.handles()
        while True:
            packet, result = ph.rxPacket(port, False) if self.protocol == 2 else ph.rxPacket(port)
            if result != COMM_SUCCESS:
                return result, None
            status = check_status(self.protocol, packet, servo_id, size)
            if status.shape is not Shape.OTHER_ID:
                return result, status
            if port.getTimeSinceStart() > port.packet_timeout:  # a stream of others' replies
                return COMM_RX_TIMEOUT, None
