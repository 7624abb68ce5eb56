import math

from hypothesis import given
from hypothesis import strategies as st

from robopose.sim import motion


def run(state, target, limits, seconds, dt=0.001):
    trace = [state]
    for _ in range(round(seconds / dt)):
        state = motion.step_position(state, target, limits, dt)
        trace.append(state)
    return trace


def test_trapezoid_reaches_cruise_speed_and_lands_on_target():
    limits = motion.Limits(velocity=1000.0, acceleration=4000.0)
    trace = run(motion.State(0.0), 2000.0, limits, 3.0)
    speeds = [s.velocity for s in trace]
    assert max(speeds) == limits.velocity
    assert trace[-1] == motion.State(2000.0)
    # ramp time v/a = 0.25 s, cruise (2000 - 250) / 1000 = 1.75 s: about 2.25 s in all
    arrival = next(i for i, s in enumerate(trace) if s.position == 2000.0) * 0.001
    assert abs(arrival - 2.25) < 0.02


def test_short_move_is_a_triangle():
    limits = motion.Limits(velocity=1000.0, acceleration=4000.0)
    trace = run(motion.State(0.0), 100.0, limits, 1.0)
    peak = max(s.velocity for s in trace)
    assert peak < limits.velocity
    assert abs(peak - math.sqrt(4000.0 * 100.0)) < 20  # v = sqrt(a d)


@given(st.floats(-3000, 3000), st.floats(300, 3000), st.floats(1000, 1e5))
def test_never_exceeds_caps_and_always_arrives(target, vmax, amax):
    limits = motion.Limits(vmax, amax)
    seconds = abs(target) / vmax + 2 * vmax / amax + 0.1
    trace = run(motion.State(0.0), target, limits, seconds, dt=0.004)
    assert all(abs(s.velocity) <= vmax + 1e-9 for s in trace)
    assert trace[-1].position == target and trace[-1].velocity == 0.0


def test_unlimited_acceleration_moves_at_full_speed_at_once():
    state = motion.step_position(motion.State(0.0), 100.0, motion.Limits(1000.0), 0.01)
    assert state.velocity == 1000.0 and state.position == 10.0


def test_time_based_profile_takes_the_requested_time():
    limits = motion.time_based_limits(1000.0, total_ms=2000, accel_ms=500,
                                      fallback=motion.Limits(1e9))
    trace = run(motion.State(0.0), 1000.0, limits, 3.0)
    arrival = next(i for i, s in enumerate(trace) if s.position == 1000.0) * 0.001
    assert abs(arrival - 2.0) < 0.03  # the discrete braking lands a step or two early


def test_time_based_ramp_is_capped_at_half_the_move():
    a = motion.time_based_limits(1000.0, 1000, 900, motion.Limits(1e9))
    b = motion.time_based_limits(1000.0, 1000, 500, motion.Limits(1e9))
    assert a == b


def test_velocity_mode_ramps_to_the_target_speed():
    state = motion.State(0.0)
    for _ in range(100):
        state = motion.step_velocity(state, 500.0, motion.Limits(1000.0, 10_000.0), 0.001)
    assert abs(state.velocity - 500.0) < 1e-9
