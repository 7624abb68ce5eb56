"""Run options and the report's last lines: how a run ended, in words."""

import pytest

from robopose.drivers.pacing import TimingStats
from robopose.drivers.play_types import Phase, PlaybackReport, PlayOptions
from robopose.drivers.safety import ClampCounts
from robopose.drivers.stream_types import StreamReport
from robopose.errors import ServoTimeout

TIMING = TimingStats(100.0, 10, 0.1, 0.0, 0.0, 0.0, 0, 0)
STREAM = StreamReport(10, ClampCounts(("a",), (0,), (0,)), 0, 0, ("a",), (0.001,), True, ("rad",))


def _last_line(phases=(), **flags):
    return PlaybackReport(TIMING, STREAM, phases, flags.pop("interrupted", False),
                          flags.pop("fault", None), **flags).format().splitlines()[-1]


def test_how_a_run_stopped_is_said_once():
    assert _last_line(((Phase.ANIMATION, 1.0), (Phase.BRAKE, 0.2), (Phase.SOFT_STOP, 1.0)),
                      interrupted=True) == "stopped   interrupted: blended to the exit pose"
    assert _last_line(((Phase.MOVE, 0.5), (Phase.BRAKE, 0.2)),
                      interrupted=True) == "stopped   interrupted: braked to rest"
    assert _last_line(((Phase.ANIMATION, 1.0), (Phase.BRAKE, 0.1)), interrupted=True, held=True) \
        == "stopped   interrupted: held where it was on a second stop request"
    assert _last_line(((Phase.ANIMATION, 1.0),), halted=True) \
        == "stopped   emergency stop: the arm holds where it was"
    refused = PlaybackReport(TIMING, STREAM, (), False, None, halted=True, refused=True).format()
    assert refused.count("stopped") == 1 and "nothing moved" in refused


def test_a_fault_comes_last_and_the_run_is_not_ok():
    fault = ServoTimeout(12, "reading Present Position")
    report = PlaybackReport(TIMING, STREAM, ((Phase.ANIMATION, 0.3),), False, fault)
    assert not report.ok and report.format().splitlines()[-1].startswith("FAULT     servo 12")


def test_speed_must_be_positive():
    with pytest.raises(ValueError, match="speed"):
        PlayOptions(speed=-1.0)
    assert PlayOptions().transition_speed == 0.5
