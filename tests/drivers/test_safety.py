"""The command limiter: limits and the per-tick step cap always hold, and clamps are counted."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robopose.drivers.safety import CommandLimiter

LOWER = np.array([-1.0, -0.5, 0.0])
UPPER = np.array([1.0, 0.5, 0.02])
CAPS = np.array([2.0, 1.0, 0.01])
values = st.lists(st.floats(-3, 3), min_size=3, max_size=3).map(np.array)


def limiter():
    return CommandLimiter(["a", "b", "c"], LOWER, UPPER, CAPS)


@given(st.lists(values, min_size=1, max_size=30), st.floats(0.001, 0.05))
def test_commands_stay_in_limits_and_under_the_step_cap(targets, dt):
    lim = limiter()
    previous = np.clip(np.zeros(3), LOWER, UPPER)
    for target in targets:
        out = lim.limit(target, previous, dt)
        assert np.all(out >= LOWER - 1e-12) and np.all(out <= UPPER + 1e-12)
        assert np.all(np.abs(out - previous) <= CAPS * dt + 1e-12)
        previous = out


def test_clamps_are_counted_per_joint_and_kind():
    lim = limiter()
    out = lim.limit(np.array([5.0, 0.001, 0.0]), np.zeros(3), 0.01)
    assert out[0] == 0.02  # 2 rad/s for 10 ms
    counts = lim.counts()
    assert counts.position == (1, 0, 0) and counts.velocity == (1, 0, 0)
    assert counts.total == 2 and "a (limit 1, speed 1)" in counts.format()
    lim.reset()
    assert lim.counts().total == 0 and lim.counts().format() == "clamps: none"


def test_a_start_outside_the_limits_is_led_back_without_a_jump():
    lim = limiter()
    previous = np.array([1.5, 0.0, 0.0])  # moved past the limit by hand
    out = lim.limit(np.array([0.0, 0.0, 0.0]), previous, 0.01)
    assert out[0] == 1.5 - 0.02
