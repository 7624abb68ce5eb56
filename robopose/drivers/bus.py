"""A Dynamixel bus with dynamixel-sdk behind it: typed errors, bounded retries, one lock.

The constructor does no I/O; :meth:`DynamixelBus.connect` opens the port (any port string,
see :mod:`robopose.drivers.port`). Every transaction holds the bus lock, so threads sharing a
bus never meet the SDK's "Port is in use!", and the SDK's busy flag is cleared even when a
transaction is interrupted (Ctrl-C). Transient failures (no reply, corrupt reply) are retried
up to ``retries`` times and counted in :attr:`DynamixelBus.retry_count`. This module holds the
port's lifetime and the single-servo transactions; the group transactions (Sync Write, (Fast)
Sync Read, group reads with re-reads) are in :mod:`robopose.drivers.bus_groups`.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass

import serial
from dynamixel_sdk import COMM_RX_CORRUPT, COMM_RX_TIMEOUT, COMM_SUCCESS, PacketHandler

from robopose.drivers.bus_groups import GroupTransactions, SyncResult, little_endian
from robopose.drivers.port import DEFAULT_LATENCY_MS, UrlPortHandler, tune_latency
from robopose.drivers.registers import X_SERIES, Register, StatusError, interpret_status
from robopose.errors import BusError, ServoFault, ServoTimeout

__all__ = ["SDK_BAUD_RATES", "DynamixelBus", "Ping", "SyncResult"]

TRANSIENT = (COMM_RX_TIMEOUT, COMM_RX_CORRUPT)
SDK_BAUD_RATES = (9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000, 921600,
                  1_000_000, 1_152_000, 2_000_000, 2_500_000, 3_000_000, 3_500_000, 4_000_000)


@dataclass(frozen=True)
class Ping:
    """A servo's answer to ping: its model number and firmware version."""

    id: int
    model_number: int
    firmware: int


class DynamixelBus(GroupTransactions):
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
        self.lock = threading.RLock()
        self._port: UrlPortHandler | None = None
        self._ph = None

    # ------------------------------------------------------------------ lifetime
    @property
    def connected(self) -> bool:
        return self._port is not None

    def connect(self) -> DynamixelBus:
        """Open the port and set the baud rate; lower the USB latency timer where possible."""
        if self._port is not None:
            return self
        port = UrlPortHandler(self.port_name, self.latency_timer_ms or DEFAULT_LATENCY_MS)
        port.baudrate = self.baudrate
        try:
            opened = port.openPort()
        except (serial.SerialException, ValueError, OSError) as exc:
            # pyserial wraps the OS error in a message that repeats the port: keep the reason.
            errno = getattr(exc, "errno", None)
            reason = os.strerror(errno) if isinstance(errno, int) and errno > 0 else str(exc)
            raise BusError(f"cannot open port {self.port_name!r}: {reason}") from exc
        if not opened:
            raise BusError(f"cannot open port {self.port_name!r} at {self.baudrate} bit/s")
        if self.latency_timer_ms is None:
            tuning = tune_latency(port.ser, self.port_name)
            if tuning.latency_ms is not None:
                port.latency_timer_ms = tuning.latency_ms
            if tuning.warning:
                self.warnings.append(tuning.warning)
        self._port = port
        self._ph = PacketHandler(float(self.protocol))
        return self

    def close(self) -> None:
        """Close the port (idempotent)."""
        port, self._port = self._port, None
        if port is not None and port.ser is not None:
            port.closePort()

    def __enter__(self) -> DynamixelBus:
        return self.connect()

    def __exit__(self, *exc) -> None:
        self.close()

    def _handles(self):
        if self._port is None:
            raise BusError(f"bus {self.port_name!r} is not connected; call connect() first")
        return self._port, self._ph

    def _done(self) -> None:
        # The SDK's busy flag stays set when a transaction is interrupted midway.
        if self._port is not None:
            self._port.is_using = False

    def _drain(self) -> None:
        """Before retrying a single-servo transaction: count it, let a late reply to the failed
        one arrive, and discard it, so it cannot pass for the reply to the next request."""
        self.retry_count += 1
        port = self._port
        if port is None:
            return
        time.sleep((2.0 * port.latency_timer_ms + 2.0) / 1000.0)
        with self.lock:
            port.clearPort()

    def describe_result(self, result: int) -> str:
        return self._ph.getTxRxResult(result) if self._ph is not None else str(result)

    # ------------------------------------------------------------------ single servos
    def ping(self, servo_id: int) -> Ping | None:
        """Ping ``servo_id``; ``None`` when it stays silent through every retry."""
        port, ph = self._handles()
        for attempt in range(self.retries + 1):
            with self.lock:
                try:
                    model, result, _ = ph.ping(port, servo_id)
                finally:
                    self._done()
            if result == COMM_SUCCESS:
                firmware = 0
                if self.protocol == 2:
                    firmware = self._try_read_firmware(servo_id)
                return Ping(servo_id, model, firmware)
            if attempt < self.retries:
                self._drain()
        return None

    def broadcast_ping(self) -> list[Ping]:
        """Every servo that answers a broadcast ping (Protocol 2.0; about 0.8 s at 1 Mbps)."""
        if self.protocol != 2:
            raise BusError("broadcast ping needs Protocol 2.0; ping IDs one by one on Protocol 1.0")
        port, ph = self._handles()
        with self.lock:
            try:
                found, result = ph.broadcastPing(port)
            finally:
                self._done()
        if result not in (COMM_SUCCESS, COMM_RX_TIMEOUT, COMM_RX_CORRUPT):
            raise BusError(f"broadcast ping failed: {self.describe_result(result)}")
        return [Ping(i, model, firmware) for i, (model, firmware) in sorted(found.items())]

    def _try_read_firmware(self, servo_id: int) -> int:
        try:
            return self.read(servo_id, X_SERIES.firmware)
        except BusError:
            return 0

    def read_status(self, servo_id: int, reg: Register) -> tuple[int, StatusError]:
        """Read ``reg`` of ``servo_id``: the value and the interpreted status error byte.

        Raises :class:`ServoTimeout` when no valid reply arrives through every retry.
        """
        self._handles()
        result = COMM_RX_TIMEOUT
        for attempt in range(self.retries + 1):
            with self.lock:
                try:
                    data, result, error = self.read_tx_rx(servo_id, reg)
                finally:
                    self._done()
            if result == COMM_SUCCESS and data is None:
                raise ServoFault(servo_id, error, f"reading {reg.name}: "
                                 f"{interpret_status(self.protocol, error).command}")
            if result == COMM_SUCCESS:
                return reg.decode(little_endian(data)), interpret_status(self.protocol, error)
            if result not in TRANSIENT and result != COMM_SUCCESS:
                break
            if attempt < self.retries:
                self._drain()
        raise ServoTimeout(servo_id, f"reading {reg.name}", self.describe_result(result))

    def read(self, servo_id: int, reg: Register) -> int:
        """Read ``reg``; a rejected instruction raises :class:`ServoFault`."""
        value, status = self.read_status(servo_id, reg)
        if status.command:
            raise ServoFault(servo_id, 0, f"reading {reg.name}: {status.command}")
        return value

    def write(self, servo_id: int, reg: Register, value: int) -> StatusError:
        """Write ``value`` to ``reg`` and wait for the status; a rejected write raises
        :class:`ServoFault`, silence :class:`ServoTimeout`."""
        port, ph = self._handles()
        data = list(reg.encode(value))
        result = COMM_RX_TIMEOUT
        for attempt in range(self.retries + 1):
            with self.lock:
                try:
                    result, error = ph.writeTxRx(port, servo_id, reg.address, reg.size, data)
                finally:
                    self._done()
            if result == COMM_SUCCESS:
                status = interpret_status(self.protocol, error)
                if status.command:
                    raise ServoFault(servo_id, error, f"writing {reg.name} = {value}: {status.command}")
                return status
            if result not in TRANSIENT:
                break
            if attempt < self.retries:
                self._drain()
        raise ServoTimeout(servo_id, f"writing {reg.name}", self.describe_result(result))
