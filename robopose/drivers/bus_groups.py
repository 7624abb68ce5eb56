"""Group transactions on a :class:`~robopose.drivers.bus.DynamixelBus`: one Sync Write,
one Sync Read or Fast Sync Read per tick, and group reads that re-read the servos that did not
answer.

The driver reads each status packet itself through the SDK's packet handler rather than through
``GroupSyncRead``, which throws the status error byte away; so every servo's Alert bit is seen
on every group read. Protocol 1.0 has no sync read, so there a group read goes servo by servo.

The SDK's ``readRx``/``readTxRx`` slice the wanted number of bytes out of whatever status packet
came back with the right ID, whatever its length: a late ping reply, or a bare error status
whose CRC bytes then pass for data. :meth:`GroupTransactions.read_reply` takes the packet from
the SDK's ``rxPacket`` (which checks the framing and CRC) and accepts it only when its LEN field
declares exactly the bytes asked for.
"""

from __future__ import annotations

import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from dynamixel_sdk import COMM_RX_CORRUPT, COMM_SUCCESS

from robopose.drivers.registers import Register, interpret_status
from robopose.errors import BusError

BROADCAST = 0xFE


@dataclass
class SyncResult:
    """What one group read returned: ``values`` by ID, the status ``errors`` byte by ID, and
    the IDs with no valid reply (``missing``)."""

    values: dict[int, int] = field(default_factory=dict)
    errors: dict[int, int] = field(default_factory=dict)
    missing: list[int] = field(default_factory=list)


def status_params(protocol: int, packet: Sequence[int]) -> list[int]:
    """The parameter bytes of a status packet as the SDK's ``rxPacket`` returns it, as many
    as its LEN field declares (Protocol 2.0: LEN counts instruction, error and CRC; 1.0: error
    and checksum)."""
    if protocol == 2:
        count = (packet[5] | packet[6] << 8) - 4
        return list(packet[9:9 + count])
    count = packet[3] - 2
    return list(packet[5:5 + count])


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

    def read_reply(self, servo_id: int, size: int) -> tuple[list[int] | None, int, int]:
        """Receive ``servo_id``'s status to a read of ``size`` bytes (the request already sent):
        ``(data, result, error)``. ``data`` is ``None`` unless the packet carries exactly
        ``size`` bytes; a packet of another length is ``COMM_RX_CORRUPT``, except a bare status
        that reports a refused instruction, which is ``COMM_SUCCESS`` so the refusal is seen."""
        port, ph = self._port, self._ph
        while True:
            packet, result = ph.rxPacket(port, False) if self.protocol == 2 else ph.rxPacket(port)
            if result != COMM_SUCCESS or packet[2 if self.protocol == 1 else 4] == servo_id:
                break
        if result != COMM_SUCCESS:
            return None, result, 0
        error = packet[4 if self.protocol == 1 else 8]
        params = status_params(self.protocol, packet)
        if len(params) == size:
            return params, COMM_SUCCESS, error
        if not params and interpret_status(self.protocol, error).command:
            return None, COMM_SUCCESS, error
        return None, COMM_RX_CORRUPT, error

    def read_tx_rx(self, servo_id: int, reg: Register) -> tuple[list[int] | None, int, int]:
        """One Read of ``reg`` from ``servo_id`` (lock held by the caller): see :meth:`read_reply`."""
        port, ph = self._handles()
        result = ph.readTx(port, servo_id, reg.address, reg.size)
        if result != COMM_SUCCESS:
            return None, result, 0
        return self.read_reply(servo_id, reg.size)

    def _read_one_into(self, reg: Register, servo_id: int, out: SyncResult) -> None:
        with self.lock:
            try:
                data, result, error = self.read_tx_rx(servo_id, reg)
            finally:
                self._done()
        if result == COMM_SUCCESS and data is not None:
            out.values[servo_id] = reg.decode(little_endian(data))
            out.errors[servo_id] = error
        else:
            out.missing.append(servo_id)

    def _sync_rx(self, reg: Register, ids: Sequence[int], out: SyncResult) -> None:
        port = self._port
        failed = False
        for servo_id in ids:
            if failed:  # a timeout zeroes the SDK's timer; give the next reply its own window
                port.setPacketTimeout(reg.size + 11)
            data, result, error = self.read_reply(servo_id, reg.size)
            if result == COMM_SUCCESS and data is not None:
                out.values[servo_id] = reg.decode(little_endian(data))
                out.errors[servo_id] = error
            else:
                out.missing.append(servo_id)
                failed = True

    def _fast_rx(self, reg: Register, ids: Sequence[int], out: SyncResult) -> None:
        port, ph = self._port, self._ph
        block = reg.size + 4  # error, id, data, crc per servo
        packet, result = ph.rxPacket(port, True)
        # LEN: the instruction, then a block per servo (the last block's CRC is the packet's)
        if result != COMM_SUCCESS or packet[4] != BROADCAST or \
                (packet[5] | packet[6] << 8) != 1 + block * len(ids):
            out.missing.extend(ids)
            return
        data = packet[8:8 + block * len(ids)]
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
