"""brake_path: from a commanded velocity to rest within the acceleration caps, all joints
together; acceleration_caps from an arm link's servo specs."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.drivers.braking import acceleration_caps, brake_path

RATE = 100.0


def _steps(goal, path):
    """Per-tick steps from ``goal`` through ``path`` and one more tick at the last row."""
    positions = np.vstack([goal, path, path[-1:]]) if len(path) else np.vstack([goal, goal])
    return np.diff(positions, axis=0)


def test_full_speed_brakes_linearly_to_rest():
    goal = np.array([0.3, -0.1])
    velocity = np.array([2.0, -1.0])  # [rad/s]
    caps = np.array([8.0, 8.0])  # [rad/s²]: 2 rad/s needs 0.25 s = 25 ticks
    path = brake_path(goal, velocity, caps, RATE)
    assert path.shape == (24, 2)
    steps = np.vstack([velocity / RATE, _steps(goal, path)])
    # Every tick takes the same share off each joint's step, so they reach rest together.
    changes = np.diff(steps, axis=0)
    assert np.allclose(changes, changes[0]) and np.allclose(steps[-1], 0)
    assert np.all(np.abs(changes) <= caps / RATE**2 + 1e-12)
    # Constant deceleration over 0.25 s from 2 rad/s covers v·T/2 less the last half tick.
    assert path[-1, 0] - goal[0] == pytest.approx(2.0 * 0.25 / 2 - 2.0 / RATE / 2, rel=1e-9)


@given(velocity=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
       caps=st.lists(st.one_of(st.floats(0.5, 20.0), st.just(math.nan)), min_size=3, max_size=3),
       rate=st.sampled_from([30.0, 60.0, 100.0, 250.0]))
def test_no_step_changes_by_more_than_a_cap_and_the_arm_ends_at_rest(velocity, caps, rate):
    goal = np.array([0.1, 0.2, -0.3])
    velocity, caps = np.array(velocity), np.array(caps)
    path = brake_path(goal, velocity, caps, rate)
    steps = np.vstack([velocity / rate, _steps(goal, path)])
    capped = np.isfinite(caps)
    changes = np.abs(np.diff(steps, axis=0))[:, capped]
    assert np.all(changes <= caps[capped] / rate**2 * (1 + 1e-9) + 1e-15)
    # One shared profile: each joint keeps the same share of its first step, capped or not.
    moving = np.abs(velocity) > 1e-9
    shares = steps[:, moving] / (velocity[moving] / rate)
    assert np.allclose(shares, shares[:, :1], atol=1e-6)
    # Along the way every joint keeps its direction and never speeds up.
    assert np.all(steps * np.sign(velocity) >= -1e-15)
    assert np.all(np.abs(steps[1:]) <= np.abs(velocity) / rate + 1e-15)


def test_no_brake_when_the_next_tick_may_stop_already():
    goal = np.zeros(2)
    caps = np.array([8.0, 8.0])
    assert brake_path(goal, np.array([0.08, 0.0]), caps, RATE).shape == (0, 2)  # 8e-4 rad/tick
    assert brake_path(goal, np.zeros(2), caps, RATE).shape == (0, 2)
    assert brake_path(goal, np.array([0.09, 0.0]), caps, RATE).shape == (1, 2)


def test_without_any_acceleration_cap_there_is_nothing_to_brake_for():
    path = brake_path(np.zeros(2), np.array([2.0, 1.0]), np.array([math.nan, math.nan]), RATE)
    assert path.shape == (0, 2)


def test_acceleration_caps_follow_the_servo_specs(omx, connect):
    link, _, _ = connect(omx)
    assert acceleration_caps(link) == pytest.approx([8.0, 8.0, 8.0, 10.0, 0.2])
