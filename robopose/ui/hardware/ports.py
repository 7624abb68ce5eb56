"""Ports for the hardware panel: what to open for a port name, the machine's serial ports, and
the connect check's result in plain words."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from serial.tools import list_ports

from robopose.drivers import ArmLink
from robopose.errors import ServoMismatch


@dataclass(frozen=True)
class PortLease:
    """A port to open (``url``), the reply latency to assume [ms] (None: ask the adapter), and
    what to call when the editor lets go of it."""

    url: str
    latency_ms: float | None = None
    release: Callable[[], None] | None = None


PortResolver = Callable[[str], PortLease]


def system_ports() -> list[str]:
    """The machine's serial ports, as pyserial lists them."""
    return sorted(p.device for p in list_ports.comports())


def describe_check(port: str, link: ArmLink) -> tuple[str, ...]:
    """The connect check's result in plain words."""
    models = sorted({s.model.name for s in link.servos})
    ids = ", ".join(f"{s.id} ({s.joint})" for s in link.servos)
    return (f"Connected to {port}.",
            f"Found all {len(link.servos)} servos the config lists: {ids}.",
            f"Models match ({', '.join(models)}); every servo is in position control.")


def describe_mismatch(exc: ServoMismatch) -> tuple[str, ...]:
    missing = [p for p in exc.problems if p.endswith("no reply")]
    other = [p for p in exc.problems if not p.endswith("no reply")]
    lines = [f"Found {len(exc.found)} of the {len(exc.expected)} servos the config lists; "
             "nothing was moved."]
    lines += [f"Missing: {p.removesuffix(': no reply')}" for p in missing]
    lines += [f"Mismatched: {p}" for p in other]
    return tuple(lines)
