"""The reads a streaming session makes besides its per-tick Present Position: the Fast Sync
Read probe, the questions asked when a servo misbehaves (is its Bus Watchdog tripped? what
does its Hardware Error Status say?), and re-arming or disarming the watchdog."""

from __future__ import annotations

import contextlib

from robopose.drivers.link import ArmLink
from robopose.drivers.registers import WATCHDOG_TRIPPED, hardware_error_names
from robopose.errors import BusError, HardwareFault


def fast_read_works(link: ArmLink) -> bool:
    """Whether every servo answers a Fast Sync Read (Protocol 2.0 only; two tries)."""
    if link.protocol != 2:
        return False
    return any(not link.read_positions(fast=True, retries=0).missing for _ in range(2))


def tripped_watchdog(link: ArmLink) -> int | None:
    """The link index of the first servo whose Bus Watchdog reads -1, or ``None`` (servos
    that do not answer this one read are not counted: silence has its own budget)."""
    values = link.read_watchdog()
    for k, servo in enumerate(link.servos):
        if values.get(servo.id) == WATCHDOG_TRIPPED:
            return k
    return None


def watchdog_tripped_on(link: ArmLink, k: int) -> bool:
    """Whether servo ``k``'s Bus Watchdog reads -1 (``False`` when it cannot be read)."""
    servo = link.servos[k]
    reg = servo.table.bus_watchdog
    if reg is None:
        return False
    with contextlib.suppress(BusError):
        return link.read_register(servo.id, reg) == WATCHDOG_TRIPPED
    return False


def hardware_fault(link: ArmLink, k: int, status_error: int) -> HardwareFault:
    """The :class:`HardwareFault` of servo ``k``, its Hardware Error Status read where it has one."""
    servo = link.servos[k]
    bits = status_error
    reg = servo.table.hardware_error
    if reg is not None:
        try:
            bits = link.read_register(servo.id, reg)
        except BusError:
            bits = 0
    return HardwareFault(servo.id, servo.joint, bits,
                         hardware_error_names(link.protocol, bits) or ("unreported",))


def rearm_watchdog(link: ArmLink, timeout_s: float) -> bool:
    """After a pause that may have tripped it: clear every servo's Bus Watchdog and arm it
    again at ``timeout_s`` [s]; ``False`` when there is none (or ``timeout_s`` is 0)."""
    if timeout_s > 0 and link.arm_watchdog_all(0):
        link.arm_watchdog_all(timeout_s)
        return True
    return False


def disarm_watchdog(link: ArmLink) -> None:
    """Disarm every servo's Bus Watchdog that answers; a silent servo cannot be disarmed, and
    its own watchdog stops it."""
    with contextlib.suppress(BusError):
        link.set_watchdog(0)
