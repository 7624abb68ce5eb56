"""One-line descriptions of bus transactions, for ``robopose sim -v``."""

from __future__ import annotations

from robopose.sim import codec1, codec2
from robopose.sim.bus import Transaction

NAMES_2 = {0x01: "PING", 0x02: "READ", 0x03: "WRITE", 0x04: "REG_WRITE", 0x05: "ACTION",
           0x06: "FACTORY_RESET", 0x08: "REBOOT", 0x10: "CLEAR", 0x82: "SYNC_READ",
           0x83: "SYNC_WRITE", 0x8A: "FAST_SYNC_READ", 0x92: "BULK_READ", 0x93: "BULK_WRITE",
           0x9A: "FAST_BULK_READ"}
NAMES_1 = {0x01: "PING", 0x02: "READ", 0x03: "WRITE", 0x04: "REG_WRITE", 0x05: "ACTION",
           0x06: "RESET", 0x83: "SYNC_WRITE", 0x92: "BULK_READ"}


def _requests(data: bytes) -> list[str]:
    found = [
        f"P2 {NAMES_2.get(p.instruction, hex(p.instruction))} id {p.id}"
        for p in codec2.Parser().feed(data) if isinstance(p, codec2.Packet)
    ]
    if not found:
        found = [
            f"P1 {NAMES_1.get(p.instruction, hex(p.instruction))} id {p.id}"
            for p in codec1.Parser().feed(data) if isinstance(p, codec1.Packet)
        ]
    return found or ["unparsed"]


def describe(record: Transaction, *, hex_dump: bool = False) -> str:
    """``t=1.234567s P2 SYNC_READ id 254 (20 B) -> 6 replies (90 B), wire 4.100 ms``."""
    text = (f"t={record.time:.6f}s {', '.join(_requests(record.request))} "
            f"({len(record.request)} B) -> {len(record.replies)} replies "
            f"({len(record.reply_bytes)} B), wire {record.duration * 1e3:.3f} ms")
    if hex_dump:
        text += f"\n  > {record.request.hex(' ')}"
        for reply in record.replies:
            text += f"\n  < {reply.data.hex(' ')}"
    return text
