"""Key reduction: a recorded motion becomes a few keys per joint, and the timeline they make
plays within the tolerance at every recorded sample (measured through the timeline itself)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.errors import ModelError
from robopose.motion import Animation, Interpolation, Keyframe, PartialPose, Timeline
from robopose.motion.key_reduction import joint_tolerances, reduce_keys, smooth_curve
from tests.motion.support import TREE

JOINTS = TREE.independent  # shoulder, elbow (rad), lift (prismatic, m), wrist (rad)


def hand_motion(rng: np.random.Generator, seconds: float, rate: float, noise: float = 0.0):
    """Moves between random targets with pauses, as a hand poses a limp arm: ``(t, values)``."""
    t = np.arange(round(seconds * rate) + 1) / rate
    values = np.empty((len(t), len(JOINTS)))
    for j, name in enumerate(JOINTS):
        joint = TREE.joint(name)
        lo, hi = joint.lower * 0.8, joint.upper * 0.8
        q, at, column = rng.uniform(lo, hi), 0.0, np.empty(len(t))
        while at < t[-1] + 1e-9:
            move, pause = rng.uniform(0.3, 2.0), rng.uniform(0.0, 1.0)
            goal = rng.uniform(lo, hi)
            s = np.clip((t - at) / move, 0.0, 1.0)
            inside = (t >= at) & (t < at + move + pause)
            column[inside] = (q + (goal - q) * (10 * s**3 - 15 * s**4 + 6 * s**5))[inside]
            q, at = goal, at + move + pause
        values[:, j] = column
    return t, values + rng.normal(0.0, noise, values.shape) if noise else values


def played(reduction, times):
    animation = Animation("arm.yaml", reduction.timeline)
    return animation.timeline.sample_many(times)[:, [TREE.index(n) for n in JOINTS]]


@given(seed=st.integers(0, 2**32 - 1), seconds=st.floats(0.05, 6.0),
       rate=st.sampled_from([30.0, 60.0, 100.0, 250.0]), degrees=st.floats(0.05, 5.0),
       noisy=st.booleans())
def test_the_played_motion_stays_within_the_tolerance_at_every_sample(seed, seconds, rate, degrees,
                                                                     noisy):
    rng = np.random.default_rng(seed)
    t, values = hand_motion(rng, seconds, rate, noise=0.001 if noisy else 0.0)
    tolerance = joint_tolerances(TREE, JOINTS, math.radians(degrees), degrees * 1e-3)
    reduction = reduce_keys(TREE, JOINTS, t + 7.25, values, tolerance)  # any origin
    error = np.abs(played(reduction, t) - values)
    assert np.all(error <= tolerance), (error.max(axis=0), tolerance)
    assert reduction.timeline.duration == pytest.approx(t[-1])
    assert reduction.worst == pytest.approx(tuple(error.max(axis=0)), abs=1e-12)
    # each joint keeps its own keys, its first and last sample among them
    for j, name in enumerate(JOINTS):
        frames = [k for k in reduction.timeline.keys if name in k.pose]
        assert len(frames) == reduction.keys[j] <= len(t)
        assert frames[0].time == 0.0 and frames[-1].time == pytest.approx(t[-1])
    assert all(k.interpolation is Interpolation.SMOOTH for k in reduction.timeline.keys)


@given(seed=st.integers(0, 2**32 - 1), count=st.integers(3, 80))
def test_the_reduction_measures_the_curve_the_timeline_plays(seed, count):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.005, 0.2, count))
    v = rng.uniform(-1.0, 1.0, count)
    keys = np.unique(np.concatenate([[0, count - 1], rng.choice(count, count // 3)]))
    timeline = Timeline(TREE, [Keyframe(float(t[i]), PartialPose(TREE, {"elbow": float(v[i])}))
                               for i in keys])
    ours = smooth_curve(t, v, keys)
    theirs = timeline.sample_many(t)[:, TREE.index("elbow")]
    assert ours == pytest.approx(theirs, abs=1e-12)


def test_a_hand_motion_needs_far_fewer_keys_than_a_fixed_step_at_the_same_error():
    rng = np.random.default_rng(3)
    t, values = hand_motion(rng, 30.0, 100.0)
    tolerance = joint_tolerances(TREE, JOINTS)
    reduction = reduce_keys(TREE, JOINTS, t, values, tolerance)
    fixed = None
    for step in range(len(t) - 1, 0, -1):  # the coarsest fixed step that is as good
        picks = np.unique(np.append(np.arange(0, len(t), step), len(t) - 1))
        curves = np.stack([smooth_curve(t, values[:, j], picks) for j in range(len(JOINTS))], 1)
        if np.all(np.abs(curves - values) <= tolerance):
            fixed = len(picks) * len(JOINTS)
            break
    assert fixed is not None and reduction.total_keys * 2 < fixed


def test_a_joint_that_does_not_move_keeps_two_keys_and_one_sample_keeps_one():
    t = np.arange(50) / 100.0
    values = np.zeros((50, len(JOINTS)))
    values[:, 0] = np.linspace(0.0, 1.0, 50)
    reduction = reduce_keys(TREE, JOINTS, t, values)
    assert reduction.keys[1:] == (2, 2, 2)
    # a ramp: the smooth curve starts and ends at rest, so a few keys near its ends
    assert 2 < reduction.keys[0] < 12 and reduction.worst[0] <= math.radians(0.5)
    one = reduce_keys(TREE, JOINTS, [3.0], np.ones((1, len(JOINTS))) * 0.1)
    assert one.keys == (1, 1, 1, 1) and one.timeline.duration == 0.0


@pytest.mark.parametrize(("times", "values", "tolerance", "message"), [
    ([0.0, 0.01], np.zeros((2, 4)), 0.0, "positive"),
    ([0.0, 0.01], np.zeros((2, 4)), math.nan, "positive"),
    ([0.0, 0.0], np.zeros((2, 4)), 0.01, "increase"),
    ([0.0, 0.01], np.zeros((3, 4)), 0.01, "shape"),
    ([], np.zeros((0, 4)), 0.01, "at least one"),
    ([0.0, 0.01], np.full((2, 4), np.inf), 0.01, "finite"),
])
def test_bad_input_is_a_model_error_that_says_what(times, values, tolerance, message):
    with pytest.raises(ModelError, match=message):
        reduce_keys(TREE, JOINTS, times, values, tolerance)


def test_a_tolerance_by_name_must_name_every_joint():
    with pytest.raises(ModelError, match="lift"):
        reduce_keys(TREE, JOINTS, [0.0], np.zeros((1, 4)),
                    {"shoulder": 0.01, "elbow": 0.01, "wrist": 0.01})
    with pytest.raises(ModelError, match="nope"):
        reduce_keys(TREE, ("nope",), [0.0], np.zeros((1, 1)))
