"""Ports for the hardware panel: what to open for a port name, how a connection is made (the
driver's follower factory, passed in from the command line, so the ui never builds a bus), the
machine's serial ports, and the connect check's result in plain words."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from serial.tools import list_ports

from robopose.drivers import ArmLink, FollowOptions, LiveFollower, LiveFollowerFactory
from robopose.errors import ServoMismatch
from robopose.model import Arm


@dataclass(frozen=True)
class PortLease:
    """A port to open (``url``), the reply latency to assume [ms] (None: ask the adapter), and
    what to call when the editor lets go of it."""

    url: str
    latency_ms: float | None = None
    release: Callable[[], None] | None = None


PortResolver = Callable[[str], PortLease]


@dataclass(frozen=True)
class Connection:
    """An arm connected on a port: the follower that owns its link, and what to call once the
    follower has closed the port (a simulated bus is unregistered)."""

    follower: LiveFollower
    release: Callable[[], None] | None = None

    def close(self) -> None:
        """Stop and hold (the follower's one stop path), close the port, let it go."""
        try:
            self.follower.close()
        finally:
            if self.release is not None:
                self.release()


Connector = Callable[[Arm, str, FollowOptions], Connection]


def follow_ports(factory: LiveFollowerFactory, resolve: PortResolver | None = None) -> Connector:
    """A connector that opens the port ``resolve`` makes of a port name (default: the name as
    it is) with ``factory`` (:func:`robopose.drivers.open_live_follower` with the command
    line's settings); the lease is let go when the connect fails, or with the connection."""

    def connect(arm: Arm, port: str, options: FollowOptions) -> Connection:
        lease = resolve(port) if resolve is not None else PortLease(port)
        try:
            follower = factory(arm, lease.url, latency_ms=lease.latency_ms, options=options)
        except BaseException:
            if lease.release is not None:
                lease.release()
            raise
        return Connection(follower, lease.release)

    return connect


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
