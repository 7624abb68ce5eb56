"""Streaming options and report values."""

import pytest

from robopose.drivers.safety import ClampCounts
from robopose.drivers.stream_types import StreamOptions, StreamReport


def test_silence_budget_in_ticks():
    assert StreamOptions(rate_hz=100, silence_budget_s=0.05).silence_ticks == 5
    assert StreamOptions(rate_hz=50, silence_budget_s=0.001).silence_ticks == 1


def test_rate_must_be_positive():
    with pytest.raises(ValueError, match="positive number of Hz"):
        StreamOptions(rate_hz=0)


def test_worst_tracking_names_joint_and_unit():
    clamps = ClampCounts(("a", "b"), (0, 0), (0, 0))
    report = StreamReport(10, clamps, 0, 0, ("a", "b"), (0.01, 0.002), True, ("rad", "m"))
    assert report.worst() == ("a", 0.01, "rad")
    empty = StreamReport(0, ClampCounts((), (), ()), 0, 0, (), (), False)
    assert empty.worst() == ("-", 0.0, "")
