"""The timeline strip's geometry: rows, time ↔ pixel, key hit-testing."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.ui.timeline.layout import KEY_HIT_PX, StripLayout, StripZone, key_at, strip_for


def test_rows_from_top_to_bottom():
    lay = StripLayout(0, 600, 980, 150)
    assert lay.zone(10, 605) is StripZone.HEADER
    assert lay.zone(10, lay.ruler_y + 1) is StripZone.RULER
    assert lay.zone(10, lay.lane_mid) is StripZone.LANE
    assert lay.zone(10, lay.marks_y + 1) is StripZone.MARKS
    assert lay.zone(10, 599) is StripZone.NONE and lay.zone(990, 650) is StripZone.NONE


@given(st.floats(0.0, 30.0), st.floats(0.5, 60.0))
def test_time_and_pixels_round_trip(t, span):
    lay = StripLayout(0, 600, 980, 150)
    assert lay.x_to_time(lay.time_to_x(t, span), span) == pytest.approx(t, abs=1e-9)


def test_key_hit_test_picks_the_nearest_marker_in_the_lane():
    lay = StripLayout(0, 600, 980, 150)
    span = 4.0
    times = [0.0, 1.0, 1.02]
    x = lay.time_to_x(1.02, span) + 1
    assert key_at(lay, times, span, x, lay.lane_mid) == 2
    assert key_at(lay, times, span, lay.time_to_x(2.0, span), lay.lane_mid) is None
    assert key_at(lay, times, span, x, lay.ruler_y + 2) is None
    assert key_at(lay, times, span, lay.time_to_x(0.0, span) + KEY_HIT_PX, lay.lane_mid) == 0


def test_strip_along_the_bottom_of_a_rect():
    lay = strip_for((0, 0, 980, 772))
    assert (lay.x, lay.y + lay.height, lay.width) == (0, 772, 980)
