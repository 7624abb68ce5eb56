"""Clocks for the simulated bus: virtual time that only moves when told, or the wall clock."""

from __future__ import annotations

import time
from typing import Protocol


class Clock(Protocol):
    def now(self) -> float:
        """Bus time [s]."""
        ...

    def advance(self, dt: float) -> None:
        """Let ``dt`` [s] pass (a no-op for a clock that runs on its own)."""
        ...

    @property
    def virtual(self) -> bool: ...


class VirtualClock:
    """Time that moves only through :meth:`advance` or :meth:`set` (deterministic tests)."""

    virtual = True

    def __init__(self, start: float = 0.0) -> None:
        self._t = float(start)

    def now(self) -> float:
        return self._t

    def advance(self, dt: float) -> None:
        if dt < 0:
            raise ValueError(f"time cannot go back: advance({dt})")
        self._t += dt

    def set(self, t: float) -> None:
        if t < self._t:
            raise ValueError(f"time cannot go back: {t} < {self._t}")
        self._t = float(t)


class RealClock:
    """Monotonic wall-clock time since construction; advancing it is a no-op."""

    virtual = False

    def __init__(self) -> None:
        self._origin = time.monotonic()

    def now(self) -> float:
        return time.monotonic() - self._origin

    def advance(self, dt: float) -> None:
        pass


class BusTime:
    """The clock a driver paces itself by, on a simulated bus in virtual time.

    ``now()`` reads the bus's time [s] and ``sleep_until(t)`` moves the bus on to ``t``, so a
    control loop run against the simulator takes no wall time and stays deterministic. It
    meets the drivers' clock protocol by shape, so neither package imports the other.
    """

    def __init__(self, bus) -> None:
        self.bus = bus

    def now(self) -> float:
        return self.bus.time

    def sleep_until(self, t: float) -> None:
        self.bus.advance_to(t)
