"""Joint value ↔ tick conversions: round trips, direction, offset, ratio, ranges."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.drivers.units import (
    TickMap,
    intersect,
    joint_range_to_ticks,
    joint_to_ticks,
    joint_to_ticks_exact,
    ticks_range_to_joint,
    ticks_to_joint,
)
from robopose.errors import UnsafeCommand
from robopose.model import ServoSpec, servo_model

X = servo_model("XM430-W350")
AX = servo_model("AX-12A")
specs = st.builds(
    ServoSpec,
    joint=st.just("j"),
    id=st.just(1),
    model=st.just("XM430-W350"),
    direction=st.sampled_from([1, -1]),
    offset=st.floats(-0.5, 0.5),
    ratio=st.sampled_from([1.0, 2.5, 100.0]),
)


def test_zero_is_the_models_zero_tick():
    assert joint_to_ticks(0.0, ServoSpec("j", 1, "XM430-W350"), X) == 2048
    assert joint_to_ticks(0.0, ServoSpec("j", 1, "AX-12A"), AX) == 512


def test_a_quarter_turn_on_the_x_series_is_1024_ticks_and_direction_flips_it():
    plain = ServoSpec("j", 1, "XM430-W350")
    reverse = ServoSpec("j", 1, "XM430-W350", direction=-1)
    assert joint_to_ticks(math.pi / 2, plain, X) == 2048 + 1024
    assert joint_to_ticks(math.pi / 2, reverse, X) == 2048 - 1024


def test_ax12_covers_300_degrees_over_1023_steps():
    spec = ServoSpec("j", 1, "AX-12A")
    assert math.isclose(ticks_to_joint(1023, spec, AX) - ticks_to_joint(0, spec, AX), math.radians(300))


def test_offset_shifts_the_servo_angle():
    spec = ServoSpec("j", 1, "XM430-W350", offset=X.rad_per_tick * 100)
    assert joint_to_ticks(0.0, spec, X) == 2148


@given(specs, st.floats(-1.0, 1.0))
def test_ticks_round_trip_within_half_a_tick(spec, q):
    ticks = joint_to_ticks(q, spec, X)
    back = ticks_to_joint(ticks, spec, X)
    per_tick = X.rad_per_tick / spec.ratio
    assert abs(back - q) <= per_tick / 2 + 1e-12
    assert joint_to_ticks(back, spec, X) == ticks


@given(specs, st.integers(0, 4095))
def test_joint_round_trip_is_exact_on_ticks(spec, ticks):
    assert joint_to_ticks(ticks_to_joint(ticks, spec, X), spec, X) == ticks


@given(specs, st.floats(-0.6, 0.0), st.floats(0.0, 0.6))
def test_tick_range_stays_inside_the_joint_range(spec, lower, upper):
    lo, hi = joint_range_to_ticks(lower, upper, spec, X)
    a, b = ticks_range_to_joint(lo, hi, spec, X)
    half = X.rad_per_tick / spec.ratio / 2 + 1e-9
    if hi - lo >= 1:
        assert lower - 1e-9 <= a <= b <= upper + 1e-9
    else:  # narrower than a tick: the nearest tick
        assert lower - half <= a <= b <= upper + half


def test_intersect():
    assert intersect((-1.0, 1.0), (0.0, 2.0)) == (0.0, 1.0)
    assert intersect((-1.0, 0.0), (0.5, 2.0)) is None


@given(st.lists(specs, min_size=1, max_size=5), st.data())
def test_tick_map_matches_the_scalar_functions_and_clips(spec_list, data):
    n = len(spec_list)
    q = np.array(data.draw(st.lists(st.floats(-0.01, 0.01), min_size=n, max_size=n)))
    tmap = TickMap(spec_list, [X] * n, [0] * n, [4095] * n)
    ticks = tmap.to_ticks(q)
    for k, spec in enumerate(spec_list):
        assert ticks[k] == joint_to_ticks(q[k], spec, X)
        assert math.isclose(tmap.to_joint(ticks)[k], ticks_to_joint(ticks[k], spec, X), abs_tol=1e-12)
    # Within a tick of the range rounds into it; farther out is refused, never converted.
    centre = TickMap(spec_list, [X] * n, list(ticks - 5), list(ticks + 5))
    assert np.array_equal(centre.to_ticks(q), ticks)
    edge = TickMap(spec_list, [X] * n, list(ticks), list(ticks))
    half = np.array([0.4 * X.rad_per_tick / (s.direction * s.ratio) for s in spec_list])
    assert np.array_equal(edge.to_ticks(q + half), ticks)
    far = np.array([25 * X.rad_per_tick / (s.direction * s.ratio) for s in spec_list])
    with pytest.raises(UnsafeCommand, match=f"joint '{spec_list[0].joint}'"):
        edge.to_ticks(q + far)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 1e308, -1e308])
def test_to_ticks_refuses_what_is_not_a_finite_value_in_range(bad):
    spec = ServoSpec("wrist", 1, "XM430-W350")
    tmap = TickMap([spec, ServoSpec("elbow", 2, "XM430-W350")], [X, X], [0, 0], [4095, 4095])
    with pytest.raises(UnsafeCommand) as info:
        tmap.to_ticks(np.array([0.0, bad]))
    err = info.value
    assert err.joint == "elbow" and (err.value == bad or (math.isnan(bad) and math.isnan(err.value)))
    assert "elbow" in str(err) and "nothing of it was sent" in str(err)


def test_exact_ticks_are_not_rounded():
    spec = ServoSpec("j", 1, "XM430-W350")
    assert joint_to_ticks_exact(X.rad_per_tick / 4, spec, X) == 2048.25


def test_the_simulator_places_servos_with_the_drivers_conversion(omx):
    import robopose.sim as sim
    from robopose.drivers.units import joint_to_ticks

    rng = np.random.default_rng(3)
    for _ in range(20):
        values = {s.joint: float(rng.uniform(*omx.tree.limits(s.joint))) for s in omx.servos}
        bus = sim.SimBus.from_arm(omx, joint_values=values)
        for spec in omx.servos:
            expected = joint_to_ticks(values[spec.joint], spec, spec.servo_model)
            assert bus[spec.id].get("Present Position") == expected
