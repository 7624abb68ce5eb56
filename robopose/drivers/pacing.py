"""Absolute-deadline pacing through an injected clock, and the timing statistics it keeps.

Tick ``k`` is due at ``start + k / rate``. Sleeping to a deadline (never for a period)
keeps the rate exact however long each tick took; a tick that wakes more than one period late
skips the deadlines it missed rather than bursting to catch up, and is counted late.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import time
from dataclasses import dataclass
from typing import Protocol

import numpy as np

LATE_THRESHOLD_S = 0.002  # a tick that wakes more than 2 ms after its deadline is late


class Clock(Protocol):
    """Time for the driver: the wall clock on hardware, the simulator's virtual time in tests."""

    def now(self) -> float:
        """Current time [s] (any origin, monotonic)."""
        ...

    def sleep_until(self, t: float) -> None:
        """Return at time ``t`` [s] (at once when it has passed)."""
        ...


def _tighten_timer_slack() -> None:
    """Ask Linux to end this thread's sleeps within 1 µs of their deadline (its default slack is
    50 µs); elsewhere, or when refused, nothing changes."""
    if not sys.platform.startswith("linux"):
        return
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_TIMERSLACK, 1000, 0, 0, 0)


_PR_SET_TIMERSLACK = 29


class MonotonicClock:
    """The wall clock (``time.perf_counter``); sleeps, then spins the last ``spin_s`` [s] so
    the wake-up lands within microseconds of the deadline even when the OS wakes a sleeper
    late."""

    def __init__(self, spin_s: float = 0.001) -> None:
        self.spin_s = spin_s
        _tighten_timer_slack()

    def now(self) -> float:
        return time.perf_counter()

    def sleep_until(self, t: float) -> None:
        remaining = t - time.perf_counter()
        if remaining > self.spin_s:
            time.sleep(remaining - self.spin_s)
        while time.perf_counter() < t:
            pass


def raise_priority(priority: int = 10) -> str | None:
    """Run the calling thread under the real-time FIFO scheduler at ``priority`` (Linux), so
    other busy processes cannot delay its wake-ups by a time slice. Returns ``None`` on success,
    else why not (not Linux, or not permitted: it needs root or CAP_SYS_NICE)."""
    if not hasattr(os, "sched_setscheduler"):
        return "real-time scheduling is not available on this system"
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (OSError, ValueError) as exc:
        return f"cannot raise the scheduling priority: {exc}"
    return None


@dataclass(frozen=True)
class TimingStats:
    """Pacing over a run: ``ticks`` run in ``elapsed`` [s]; lateness [s] of each wake-up
    after its deadline summarised as median and 99th percentile; ``late`` ticks woke more than
    :data:`LATE_THRESHOLD_S` late; ``skipped`` deadlines were dropped after an overrun."""

    rate_hz: float
    ticks: int
    elapsed: float
    jitter_p50: float
    jitter_p99: float
    jitter_max: float
    late: int
    skipped: int

    @property
    def achieved_hz(self) -> float:
        return self.ticks / self.elapsed if self.elapsed > 0 else 0.0

    def format(self) -> str:
        return (f"{self.ticks} ticks in {self.elapsed:.2f} s: {self.achieved_hz:.1f} Hz "
                f"(asked {self.rate_hz:g} Hz); jitter p50 {self.jitter_p50 * 1e3:.3f} ms, "
                f"p99 {self.jitter_p99 * 1e3:.3f} ms, max {self.jitter_max * 1e3:.3f} ms; "
                f"{self.late} late (> {LATE_THRESHOLD_S * 1e3:g} ms), {self.skipped} skipped")


class Pacer:
    """Wakes at ``rate_hz`` [Hz] on ``clock``; :meth:`wait` returns the deadline it woke for."""

    def __init__(self, clock: Clock, rate_hz: float) -> None:
        if not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"rate must be a positive number of Hz, got {rate_hz!r}")
        self.clock = clock
        self.rate_hz = float(rate_hz)
        self.period = 1.0 / self.rate_hz
        self._start: float | None = None
        self._k = 0
        self._lateness: list[float] = []
        self._skipped = 0
        self._last_wake = 0.0

    @property
    def started(self) -> bool:
        return self._start is not None

    def start(self) -> float:
        """Begin the schedule now; tick 0 is due at once. Returns the start time [s]."""
        self._start = self.clock.now()
        self._k = 0
        self._lateness.clear()
        self._skipped = 0
        return self._start

    def wait(self) -> float:
        """Sleep until the next deadline; returns that deadline [s] (the tick's nominal time)."""
        start = self.start() if self._start is None else self._start
        deadline = start + self._k * self.period
        now = self.clock.now()
        if now - deadline >= self.period:  # overran: skip to the latest deadline that passed
            missed = int((now - deadline) / self.period)
            self._skipped += missed
            self._k += missed
            deadline = start + self._k * self.period
        else:
            self.clock.sleep_until(deadline)
        woke = self.clock.now()
        self._last_wake = woke
        self._lateness.append(max(0.0, woke - deadline))
        self._k += 1
        return deadline

    def elapsed_since_start(self) -> float:
        return 0.0 if self._start is None else self.clock.now() - self._start

    def stats(self) -> TimingStats:
        """Timing over every tick since :meth:`start`."""
        late = np.array(self._lateness, dtype=float)
        n = late.size
        if self._start is None or n == 0:
            return TimingStats(self.rate_hz, 0, 0.0, 0.0, 0.0, 0.0, 0, 0)
        # Elapsed runs to the end of the last tick's period: n ticks fill n periods.
        elapsed = max(self._last_wake - self._start, 0.0) + self.period
        return TimingStats(
            rate_hz=self.rate_hz, ticks=n, elapsed=elapsed,
            jitter_p50=float(np.percentile(late, 50)), jitter_p99=float(np.percentile(late, 99)),
            jitter_max=float(late.max()), late=int(np.count_nonzero(late > LATE_THRESHOLD_S)),
            skipped=self._skipped,
        )
