"""A Dynamixel bus with dynamixel-sdk behind it: typed errors, bounded retries, one lock.

The constructor does no I/O; :meth:`DynamixelBus.connect` opens the port (any port string,
see :mod:`robopose.drivers.port`). Every transaction holds the bus lock, so threads sharing a
bus never meet the SDK's "Port is in use!", and the SDK's busy flag is cleared even when a
transaction is interrupted (Ctrl-C). Transient failures (no reply, corrupt reply, a status of
the wrong shape, a servo reporting that the request reached it corrupted) are retried up to
``retries`` times and counted in :attr:`DynamixelBus.retry_count`.

Every status packet is checked by :func:`robopose.drivers.replies.check_status` before use:
ping, read and write send their request through the SDK's ``txPacket`` and take the reply from
its ``rxPacket``, so a value comes only from a reply of the right servo with exactly the bytes
asked for. A port that fails under the SDK raises :class:`~robopose.errors.PortLost`; the bus
is then lost for good (:attr:`DynamixelBus.lost`): every later transaction raises it again at
once, without I/O. This module holds the port's lifetime and the single-servo transactions;
the group transactions (Sync Write, (Fast) Sync Read, group reads with re-reads) are a
component it holds (:class:`~robopose.drivers.bus_groups.GroupTransactions`), and both transact
through the bus's :class:`~robopose.drivers.wire.Wire`. :class:`DynamixelBus` implements
:class:`~robopose.drivers.servo_bus.ServoBus`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence

import serial
from dynamixel_sdk import COMM_RX_CORRUPT, COMM_RX_TIMEOUT, COMM_SUCCESS

from robopose.drivers.bus_groups import GroupTransactions, little_endian
from robopose.drivers.port import DEFAULT_LATENCY_MS, UrlPortHandler, os_reason, tune_latency
from robopose.drivers.registers import Register, StatusError, interpret_status
from robopose.drivers.replies import (
    BROADCAST,
    Shape,
    Status,
    check_status,
    garbled_request,
    refuses,
)
from robopose.drivers.servo_bus import Ping, SyncResult
from robopose.drivers.wire import Packets, Wire
from robopose.errors import BusError, PortLost, ServoFault, ServoTimeout
from robopose.model.bus_rates import SDK_BAUD_RATES

__all__ = ["SDK_BAUD_RATES", "DynamixelBus", "Ping", "SyncResult"]

TRANSIENT = (COMM_RX_TIMEOUT, COMM_RX_CORRUPT)
INST_PING = 0x01
# Protocol 1.0's ping status carries no data: model number (0, 2 bytes) and firmware (2) are read.
P1_IDENTITY = Register("Model Number and Firmware Version", 0, 3)
# Replies [bytes]: a ping's status (2.0: model and firmware; 1.0: none), a bare status.
PING_REPLY = {2: 14, 1: 6}
BARE_REPLY = {2: 11, 1: 6}
PING_SIZE = {2: 3, 1: 0}
MAX_SERVOS = 253  # IDs 0..252
# A request's sender: transmits it through (port, packet handler), sets the reply timeout,
# returns the SDK's result.
Send = Callable[[UrlPortHandler, Packets], int]


class DynamixelBus:
    """One serial bus of Dynamixel servos speaking ``protocol`` (1 or 2) at ``baudrate`` [bit/s].

    ``latency_timer_ms`` [ms] sizes the reply timeout; ``None`` uses the adapter's latency
    timer when it can be read (after lowering it), else the SDK's 16 ms.
    """

    def __init__(self, port: str, baudrate: int = 1_000_000, protocol: int = 2, *,
                 retries: int = 2, latency_timer_ms: float | None = None) -> None:
        if protocol not in (1, 2):
            raise BusError(f"protocol must be 1 or 2, got {protocol!r}")
        if baudrate not in SDK_BAUD_RATES:
            raise BusError(f"{baudrate} bit/s cannot be set through dynamixel-sdk; "
                           f"choose one of {', '.join(map(str, SDK_BAUD_RATES))}")
        self.port_name = port
        self.baudrate = baudrate
        self.protocol = protocol
        self.retries = max(0, int(retries))
        self.latency_timer_ms = latency_timer_ms
        self.retry_count = 0
        self.warnings: list[str] = []
        self.wire = Wire(port, protocol)
        self.lock = self.wire.lock
        self.groups = GroupTransactions(self.wire)

    # ------------------------------------------------------------------ lifetime
    @property
    def connected(self) -> bool:
        return self.wire.connected

    @property
    def lost(self) -> PortLost | None:
        """The error that lost the port (it stays lost after :meth:`close`), or ``None``."""
        return self.wire.lost

    def connect(self) -> DynamixelBus:
        """Open the port and set the baud rate; lower the USB latency timer where possible.
        A bus whose port was lost stays lost: make a new bus to connect again."""
        lost = self.lost
        if lost is not None:
            raise PortLost(self.port_name, lost.detail)
        if self.wire.connected:
            return self
        port = UrlPortHandler(self.port_name, self.latency_timer_ms or DEFAULT_LATENCY_MS)
        port.baudrate = self.baudrate
        try:
            opened = port.openPort()
        except (serial.SerialException, ValueError, OSError) as exc:
            # pyserial wraps the OS error in a message that repeats the port: keep the reason.
            raise BusError(f"cannot open port {self.port_name!r}: {os_reason(exc)}") from exc
        if not opened:
            raise BusError(f"cannot open port {self.port_name!r} at {self.baudrate} bit/s")
        if self.latency_timer_ms is None:
            tuning = tune_latency(port.ser, self.port_name)
            if tuning.latency_ms is not None:
                port.latency_timer_ms = tuning.latency_ms
            if tuning.warning:
                self.warnings.append(tuning.warning)
        self.wire.open(port)
        return self

    def close(self) -> None:
        """Close the port (idempotent; safe after the port was lost)."""
        self.wire.close()

    def __enter__(self) -> DynamixelBus:
        return self.connect()

    def __exit__(self, *exc) -> None:
        self.close()

    def _drain(self) -> None:
        """Before retrying a single-servo transaction: count it, let a late reply to the failed
        one arrive, and discard it, so it cannot pass for the reply to the next request."""
        self.retry_count += 1
        port, _ = self.wire.handles()
        time.sleep((2.0 * port.latency_timer_ms + 2.0) / 1000.0)
        with self.lock:
            port.clearPort()

    def describe_result(self, result: int) -> str:
        return self.wire.describe(result)

    # ------------------------------------------------------------------ group transactions
    def sync_write(self, reg: Register, values: Iterable[tuple[int, int]]) -> None:
        """One Sync Write of ``reg``: ``(id, value)`` pairs (no replies on either protocol)."""
        self.groups.sync_write(reg, values)

    def sync_read(self, reg: Register, ids: Sequence[int], *, fast: bool = False) -> SyncResult:
        """Read ``reg`` from ``ids`` in one transaction (Protocol 1.0: servo by servo); no
        retries."""
        return self.groups.sync_read(reg, ids, fast=fast)

    def read_group(self, reg: Register, ids: Sequence[int], *, fast: bool = False,
                   retries: int | None = None) -> SyncResult:
        """A group read with up to ``retries`` (default: the bus's) re-reads of the IDs that
        did not answer; each re-read is counted in :attr:`retry_count`. IDs still silent
        are left in ``missing``."""
        out = self.groups.read_group(reg, ids, fast=fast,
                                     retries=self.retries if retries is None else retries)
        self.retry_count += out.retries
        return out

    # ------------------------------------------------------------------ one request, checked
    def _send_ping(self, servo_id: int) -> Send:
        def send(port: UrlPortHandler, ph: Packets) -> int:
            if self.protocol == 2:
                packet = [0] * 10
                packet[4], packet[5], packet[6], packet[7] = servo_id, 3, 0, INST_PING
            else:
                packet = [0] * 6
                packet[2], packet[3], packet[4] = servo_id, 2, INST_PING
            result = ph.txPacket(port, packet)
            if result == COMM_SUCCESS:
                port.setPacketTimeout(PING_REPLY[self.protocol])
            return result
        return send

    def _ask(self, servo_id: int, item: str, send: Send, size: int) -> Status | None:
        """Send one request to ``servo_id`` (``send(port, ph)`` transmits it and sets the reply
        timeout; it returns the SDK's result) and take its status, checked to carry ``size``
        parameter bytes. Returns a :attr:`Shape.DATA` or :attr:`Shape.REFUSED` status, or
        ``None`` when the servo stayed silent (or its replies failed their CRC) through every
        retry. Raises :class:`ServoTimeout` when its replies kept the wrong shape and
        :class:`ServoFault` when it kept reporting that the request reached it corrupted."""
        unusable: Status | None = None
        wire = self.wire
        for attempt in range(self.retries + 1):
            port, ph = wire.handles()
            status = None
            with wire.lock:
                try:
                    result = send(port, ph)
                    if result == COMM_SUCCESS:
                        result, status = wire.receive(servo_id, size)
                finally:
                    wire.done()
            if result not in TRANSIENT and result != COMM_SUCCESS:
                raise ServoTimeout(servo_id, item, self.describe_result(result))
            if status is not None:
                if not garbled_request(self.protocol, status.error) and \
                        status.shape in (Shape.DATA, Shape.REFUSED):
                    return status
                unusable = status
            if attempt < self.retries:
                self._drain()
        if unusable is None:
            return None
        if unusable.shape is Shape.WRONG:
            raise ServoTimeout(servo_id, item, f"no status of the right shape: {unusable.why}")
        raise ServoFault(servo_id, unusable.error, f"{item}: "
                         f"{interpret_status(self.protocol, unusable.error).command} in every "
                         "attempt: the request reaches the servo corrupted")

    # ------------------------------------------------------------------ single servos
    def ping(self, servo_id: int) -> Ping | None:
        """Ping ``servo_id``; ``None`` when it stays silent through every retry. On Protocol
        1.0 the model number and firmware are then read (the ping's status has no data)."""
        status = self._ask(servo_id, "ping", self._send_ping(servo_id), PING_SIZE[self.protocol])
        if status is None:
            return None
        if status.shape is Shape.REFUSED or refuses(self.protocol, status.error):
            raise ServoFault(servo_id, status.error,
                             f"ping: {interpret_status(self.protocol, status.error).command}")
        if self.protocol == 2:
            model_l, model_h, firmware = status.params
            return Ping(servo_id, model_l | model_h << 8, firmware)
        identity = self.read(servo_id, P1_IDENTITY)
        return Ping(servo_id, identity & 0xFFFF, identity >> 16)

    def broadcast_ping(self) -> list[Ping]:
        """Every servo that answers a broadcast ping (Protocol 2.0; about 0.8 s at 1 Mbps).
        Replies of the wrong shape are left out and counted in :attr:`retry_count`."""
        if self.protocol != 2:
            raise BusError("broadcast ping needs Protocol 2.0; ping IDs one by one on Protocol 1.0")
        port, ph = self.wire.handles()
        found: dict[int, Ping] = {}
        with self.lock:
            try:
                packet = [0] * 10
                packet[4], packet[5], packet[6], packet[7] = BROADCAST, 3, 0, INST_PING
                result = ph.txPacket(port, packet)
                if result != COMM_SUCCESS:
                    raise BusError(f"broadcast ping failed: {self.describe_result(result)}")
                # As long as the SDK's broadcastPing listens: every ID's reply, 3 ms apart.
                window = PING_REPLY[2] * MAX_SERVOS * port.tx_time_per_byte + 3.0 * MAX_SERVOS + 16.0
                port.setPacketTimeoutMillis(window)
                while True:
                    reply, result = ph.rxPacket(port, False)
                    if result == COMM_SUCCESS:
                        status = check_status(2, reply, None, PING_SIZE[2])
                        if status.shape is Shape.DATA and not refuses(2, status.error):
                            model_l, model_h, firmware = status.params
                            found[status.id] = Ping(status.id, model_l | model_h << 8, firmware)
                            continue
                        self.retry_count += 1
                    if port.getTimeSinceStart() > port.packet_timeout:
                        break
            finally:
                self.wire.done()
        return [found[i] for i in sorted(found)]

    def read_status(self, servo_id: int, reg: Register) -> tuple[int, StatusError]:
        """Read ``reg`` of ``servo_id``: the value and the interpreted status error byte.

        Raises :class:`ServoTimeout` when no valid reply arrives through every retry, and
        :class:`ServoFault` when the servo refuses the read (a status without data).
        """
        status = self._ask(servo_id, f"reading {reg.name}",
                           lambda port, ph: ph.readTx(port, servo_id, reg.address, reg.size), reg.size)
        if status is None:
            raise ServoTimeout(servo_id, f"reading {reg.name}", "no valid status packet")
        if status.shape is Shape.REFUSED:
            raise ServoFault(servo_id, status.error, f"reading {reg.name}: "
                             f"{interpret_status(self.protocol, status.error).command}")
        return reg.decode(little_endian(status.params)), interpret_status(self.protocol, status.error)

    def read(self, servo_id: int, reg: Register) -> int:
        """Read ``reg``; a rejected instruction raises :class:`ServoFault`."""
        value, status = self.read_status(servo_id, reg)
        if status.command:
            raise ServoFault(servo_id, 0, f"reading {reg.name}: {status.command}")
        return value

    def write(self, servo_id: int, reg: Register, value: int) -> StatusError:
        """Write ``value`` to ``reg`` and wait for the status (no data); a rejected write
        raises :class:`ServoFault`, silence :class:`ServoTimeout`."""
        data = list(reg.encode(value))
        bare = BARE_REPLY[self.protocol]

        def send(port: UrlPortHandler, ph: Packets) -> int:
            result = ph.writeTxOnly(port, servo_id, reg.address, reg.size, data)
            if result == COMM_SUCCESS:
                port.setPacketTimeout(bare)
            return result

        item = f"writing {reg.name}"
        status = self._ask(servo_id, item, send, 0)
        if status is None:
            raise ServoTimeout(servo_id, item, "no valid status packet")
        error = interpret_status(self.protocol, status.error)
        if error.command:
            raise ServoFault(servo_id, status.error, f"writing {reg.name} = {value}: {error.command}")
        return error
