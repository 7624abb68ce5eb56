"""Group transactions on a :class:`~robopose.drivers.bus.DynamixelBus`: one Sync Write,
one Sync Read or Fast Sync Read per tick, and group reads that re-read the servos that did not
answer.

The driver reads each status packet itself through the SDK's packet handler rather than through
``GroupSyncRead``, which throws the status error byte away; so every servo's Alert bit is seen
on every group read. Protocol 1.0 has no sync read, so there a group read goes servo by servo.
"""

from __future__ import annotations

import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from dynamixel_sdk import COMM_SUCCESS

from robopose.drivers.registers import Register
from robopose.errors import BusError

BROADCAST = 0xFE


@dataclass
class SyncResult:
    """What one group read returned: ``values`` by ID, the status ``errors`` byte by ID, and
    the IDs with no valid reply (``missing``)."""

    values: dict[int, int] = field(default_factory=dict)
    errors: dict[int, int] = field(default_factory=dict)
    missing: list[int] = field(default_factory=list)


def little_endian(data: Sequence[int]) -> int:
    """The unsigned value of register bytes, least significant first."""
    return int.from_bytes(bytes(data), "little")


class GroupTransactions:
    """The group transactions of :class:`~robopose.drivers.bus.DynamixelBus`, which provides
    the port and packet handler (``_handles()``, ``_port``, ``_ph``), the bus ``lock``, the
    SDK busy-flag reset ``_done()``, ``describe_result()`` and the retry settings."""

    protocol: int
    retries: int
    retry_count: int
    lock: threading.RLock
    _port: object
    _ph: object

    def sync_write(self, reg: Register, values: Iterable[tuple[int, int]]) -> None:
        """One Sync Write of ``reg``: ``(id, value)`` pairs (no replies on either protocol)."""
        port, ph = self._handles()
        param: list[int] = []
        count = 0
        for servo_id, value in values:
            param.append(servo_id)
            param.extend(reg.encode(value))
            count += 1
        if not count:
            return
        with self.lock:
            try:
                result = ph.syncWriteTxOnly(port, reg.address, reg.size, param, len(param))
            finally:
                self._done()
        if result != COMM_SUCCESS:
            raise BusError(f"sync write of {reg.name} failed: {self.describe_result(result)}")

    def sync_read(self, reg: Register, ids: Sequence[int], *, fast: bool = False) -> SyncResult:
        """Read ``reg`` from ``ids`` in one transaction (Protocol 2.0 Sync Read or Fast Sync
        Read; Protocol 1.0 reads servo by servo). No retries: :meth:`read_group` retries."""
        out = SyncResult()
        if not ids:
            return out
        if self.protocol == 1:
            for servo_id in ids:
                self._read_one_into(reg, servo_id, out)
            return out
        port, ph = self._handles()
        with self.lock:
            try:
                result = ph.syncReadTx(port, reg.address, reg.size, list(ids), len(ids), fast)
                if result != COMM_SUCCESS:
                    raise BusError(f"sync read of {reg.name} failed: {self.describe_result(result)}")
                if fast:
                    self._fast_rx(reg, ids, out)
                else:
                    self._sync_rx(reg, ids, out)
            finally:
                self._done()
        return out

    def _read_one_into(self, reg: Register, servo_id: int, out: SyncResult) -> None:
        port, ph = self._handles()
        with self.lock:
            try:
                data, result, error = ph.readTxRx(port, servo_id, reg.address, reg.size)
            finally:
                self._done()
        if result == COMM_SUCCESS and len(data) >= reg.size:
            out.values[servo_id] = reg.decode(little_endian(data[:reg.size]))
            out.errors[servo_id] = error
        else:
            out.missing.append(servo_id)

    def _sync_rx(self, reg: Register, ids: Sequence[int], out: SyncResult) -> None:
        port, ph = self._port, self._ph
        failed = False
        for servo_id in ids:
            if failed:  # a timeout zeroes the SDK's timer; give the next reply its own window
                port.setPacketTimeout(reg.size + 11)
            data, result, error = ph.readRx(port, servo_id, reg.size)
            if result == COMM_SUCCESS and len(data) >= reg.size:
                out.values[servo_id] = reg.decode(little_endian(data[:reg.size]))
                out.errors[servo_id] = error
            else:
                out.missing.append(servo_id)
                failed = True

    def _fast_rx(self, reg: Register, ids: Sequence[int], out: SyncResult) -> None:
        port, ph = self._port, self._ph
        block = reg.size + 4  # error, id, data, crc per servo
        data, result, _ = ph.fastSyncReadRx(port, BROADCAST, block * len(ids))
        if result != COMM_SUCCESS or len(data) < block * len(ids):
            out.missing.extend(ids)
            return
        wanted = set(ids)
        for k in range(len(ids)):
            chunk = data[k * block:(k + 1) * block]
            servo_id = chunk[1]
            if servo_id not in wanted:
                out.missing[:] = [i for i in ids if i not in out.values]
                return
            out.values[servo_id] = reg.decode(little_endian(chunk[2:2 + reg.size]))
            out.errors[servo_id] = chunk[0]
        out.missing.extend(i for i in ids if i not in out.values)

    def read_group(self, reg: Register, ids: Sequence[int], *, fast: bool = False,
                   retries: int | None = None) -> SyncResult:
        """A group read with up to ``retries`` (default: the bus's) re-reads of the IDs that
        did not answer; each re-read is counted in :attr:`retry_count`. IDs still silent
        are left in ``missing``."""
        out = self.sync_read(reg, ids, fast=fast)
        budget = self.retries if retries is None else retries
        while out.missing and budget > 0:
            budget -= 1
            self.retry_count += 1
            if budget == 0 and len(out.missing) > 1:
                # Last try: servo by servo, so a silent servo cannot hide the ones after it.
                again = SyncResult()
                for servo_id in out.missing:
                    self._read_one_into(reg, servo_id, again)
            else:
                again = self.sync_read(reg, out.missing)
            out.values.update(again.values)
            out.errors.update(again.errors)
            out.missing = again.missing
        return out
