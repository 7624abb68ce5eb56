"""Group transactions on a :class:`~robopose.drivers.bus.DynamixelBus`: one Sync Write,
one Sync Read or Fast Sync Read per tick, and group reads that re-read the servos that did not
answer.

The driver reads each status packet itself through the SDK's packet handler rather than through
``GroupSyncRead``, which throws the status error byte away; so every servo's Alert bit is seen
on every group read. Protocol 1.0 has no sync read, so there a group read goes servo by servo.
:class:`GroupTransactions` is a component the bus holds: it transacts through the bus's
:class:`~robopose.drivers.wire.Wire` and keeps no state of its own.

The SDK's ``readRx``/``readTxRx`` slice the wanted number of bytes out of whatever status packet
came back with the right ID, whatever its length: a late ping reply, or a bare error status
whose CRC bytes then pass for data. :meth:`~robopose.drivers.wire.Wire.receive` takes the packet from the
SDK's ``rxPacket`` (which checks the framing and CRC) and has
:func:`~robopose.drivers.replies.check_status` decide what it is; a group read takes a value
only from a reply with exactly the bytes asked for and no refusal in its error byte.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from dynamixel_sdk import COMM_SUCCESS

from robopose.drivers.registers import Register
from robopose.drivers.replies import Shape, Status, refuses, split_fast_status
from robopose.drivers.servo_bus import SyncResult
from robopose.drivers.wire import Wire
from robopose.errors import BusError

__all__ = ["GroupTransactions", "SyncResult", "little_endian"]


def little_endian(data: Sequence[int]) -> int:
    """The unsigned value of register bytes, least significant first."""
    return int.from_bytes(bytes(data), "little")


class GroupTransactions:
    """Sync Write, (Fast) Sync Read and group reads with re-reads over ``wire``."""

    def __init__(self, wire: Wire) -> None:
        self.wire = wire

    @property
    def protocol(self) -> int:
        return self.wire.protocol

    def sync_write(self, reg: Register, values: Iterable[tuple[int, int]]) -> None:
        """One Sync Write of ``reg``: ``(id, value)`` pairs (no replies on either protocol)."""
        wire = self.wire
        port, ph = wire.handles()
        param: list[int] = []
        count = 0
        for servo_id, value in values:
            param.append(servo_id)
            param.extend(reg.encode(value))
            count += 1
        if not count:
            return
        with wire.lock:
            try:
                result = ph.syncWriteTxOnly(port, reg.address, reg.size, param, len(param))
            finally:
                wire.done()
        if result != COMM_SUCCESS:
            raise BusError(f"sync write of {reg.name} failed: {wire.describe(result)}")

    def sync_read(self, reg: Register, ids: Sequence[int], *, fast: bool = False) -> SyncResult:
        """Read ``reg`` from ``ids`` in one transaction (Protocol 2.0 Sync Read or Fast Sync
        Read; Protocol 1.0 reads servo by servo). No retries: :meth:`read_group` retries."""
        out = SyncResult()
        if not ids:
            return out
        if self.protocol == 1:
            for servo_id in ids:
                self.read_one_into(reg, servo_id, out)
            return out
        wire = self.wire
        port, ph = wire.handles()
        with wire.lock:
            try:
                result = ph.syncReadTx(port, reg.address, reg.size, list(ids), len(ids), fast)
                if result != COMM_SUCCESS:
                    raise BusError(f"sync read of {reg.name} failed: {wire.describe(result)}")
                if fast:
                    self._fast_rx(reg, ids, out)
                else:
                    self._sync_rx(reg, ids, out)
            finally:
                wire.done()
        return out

    def _value_from(self, reg: Register, servo_id: int, status: Status | None,
                    out: SyncResult) -> bool:
        """Put ``status``'s value in ``out`` when it is one (exactly the bytes, no refusal)."""
        if status is None or status.shape is not Shape.DATA or refuses(self.protocol, status.error):
            return False
        out.values[servo_id] = reg.decode(little_endian(status.params))
        out.errors[servo_id] = status.error
        return True

    def read_one_into(self, reg: Register, servo_id: int, out: SyncResult) -> None:
        """Read ``reg`` of one servo into ``out`` (no retries; silence goes to ``missing``)."""
        wire = self.wire
        port, ph = wire.handles()
        status = None
        with wire.lock:
            try:
                if ph.readTx(port, servo_id, reg.address, reg.size) == COMM_SUCCESS:
                    _, status = wire.receive(servo_id, reg.size)
            finally:
                wire.done()
        if not self._value_from(reg, servo_id, status, out):
            out.missing.append(servo_id)

    def _sync_rx(self, reg: Register, ids: Sequence[int], out: SyncResult) -> None:
        port, _ = self.wire.handles()
        failed = False
        for servo_id in ids:
            if failed:  # a timeout zeroes the SDK's timer; give the next reply its own window
                port.setPacketTimeout(reg.size + 11)
            _, status = self.wire.receive(servo_id, reg.size)
            if not self._value_from(reg, servo_id, status, out):
                out.missing.append(servo_id)
                failed = True

    def _fast_rx(self, reg: Register, ids: Sequence[int], out: SyncResult) -> None:
        port, ph = self.wire.handles()
        packet, result = ph.rxPacket(port, True)
        blocks = split_fast_status(packet, ids, reg.size) if result == COMM_SUCCESS else {}
        for servo_id in ids:
            error, data = blocks.get(servo_id, (0, None))
            if data is None or refuses(2, error):
                out.missing.append(servo_id)
            else:
                out.values[servo_id] = reg.decode(little_endian(data))
                out.errors[servo_id] = error

    def read_group(self, reg: Register, ids: Sequence[int], *, fast: bool = False,
                   retries: int = 0) -> SyncResult:
        """A group read with up to ``retries`` re-reads of the IDs that did not answer, counted
        in :attr:`SyncResult.retries`. IDs still silent are left in ``missing``."""
        out = self.sync_read(reg, ids, fast=fast)
        budget = retries
        while out.missing and budget > 0:
            budget -= 1
            out.retries += 1
            if budget == 0 and len(out.missing) > 1:
                # Last try: servo by servo, so a silent servo cannot hide the ones after it.
                again = SyncResult()
                for servo_id in out.missing:
                    self.read_one_into(reg, servo_id, again)
            else:
                again = self.sync_read(reg, out.missing)
            out.values.update(again.values)
            out.errors.update(again.errors)
            out.missing = again.missing
        return out
