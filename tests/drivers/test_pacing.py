"""Absolute-deadline pacing on a scripted clock."""

import pytest

from robopose.drivers.pacing import MonotonicClock, Pacer


class ScriptedClock:
    """Virtual time; each tick's work costs ``work`` seconds, set by the test."""

    def __init__(self) -> None:
        self.t = 10.0
        self.work = 0.0
        self.sleeps = []

    def now(self) -> float:
        return self.t

    def sleep_until(self, t: float) -> None:
        self.sleeps.append(t)
        self.t = max(self.t, t)


def test_deadlines_are_absolute_whatever_the_work_takes():
    clock = ScriptedClock()
    pacer = Pacer(clock, 100.0)
    pacer.start()
    deadlines = []
    for work in (0.001, 0.007, 0.0, 0.009, 0.002):
        deadlines.append(pacer.wait())
        clock.t += work
    assert deadlines == pytest.approx([10.0 + k * 0.01 for k in range(5)])
    stats = pacer.stats()
    assert stats.ticks == 5 and stats.late == 0 and stats.skipped == 0
    assert stats.achieved_hz == pytest.approx(100.0)


def test_an_overrun_skips_missed_deadlines_and_counts_them():
    clock = ScriptedClock()
    pacer = Pacer(clock, 100.0)
    pacer.start()
    pacer.wait()
    clock.t += 0.035  # 3.5 periods of work
    deadline = pacer.wait()
    assert deadline == pytest.approx(10.03)
    stats = pacer.stats()
    assert stats.skipped == 2 and stats.late == 1
    assert stats.jitter_max == pytest.approx(0.005)
    nxt = pacer.wait()
    assert nxt == pytest.approx(10.04)


def test_rate_must_be_positive():
    with pytest.raises(ValueError, match="positive"):
        Pacer(ScriptedClock(), 0.0)


def test_monotonic_clock_never_wakes_early():
    clock = MonotonicClock()
    target = clock.now() + 0.002
    clock.sleep_until(target)
    assert clock.now() >= target
    assert "late" in Pacer(clock, 50).stats().format()
