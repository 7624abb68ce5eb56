import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.errors import ModelError, UnknownNameError
from robopose.motion import Interpolation, Keyframe, PartialPose, Timeline
from tests.motion.support import TREE, timelines

It = Interpolation


def full(**values):
    return PartialPose(TREE, TREE.pose(values).as_dict())


@given(timelines())
def test_sampling_at_key_times_returns_the_keys(tl):
    for i, key in enumerate(tl.keys):
        pose = tl.sample(key.time)
        for name, value in tl.resolved(i).items():
            assert pose[name] == value
        if key.hold:  # and the value is held until the hold ends
            later = tl.sample(key.departure)
            assert all(later[n] == v for n, v in tl.resolved(i).items())


@given(timelines(interpolations=(It.SMOOTH, It.EASE, It.LINEAR)), st.integers(0, 10_000))
def test_smooth_curves_stay_within_their_neighbouring_keys(tl, seed):
    rng = np.random.default_rng(seed)
    for j, name in enumerate(TREE.names):
        # the keys that set this joint, in order: between two of them, stay in their range
        keys = [(k.time, k.departure, tl.resolved(i)[name]) for i, k in enumerate(tl.keys)
                if name in tl.resolved(i)]
        for (_, leave, a), (arrive, _, b) in itertools.pairwise(keys):
            t = rng.uniform(leave, arrive, 50)
            q = tl.sample_many(t)[:, j]
            tol = 1e-12 * (1 + abs(a) + abs(b))
            assert q.min() >= min(a, b) - tol and q.max() <= max(a, b) + tol


@given(timelines(interpolations=(It.LINEAR,), masked=False, holds=False), st.floats(0, 1))
def test_linear_segments_are_exact(tl, u):
    for i, (a, b) in enumerate(zip(tl.keys, tl.keys[1:])):
        t = a.time + u * (b.time - a.time)
        expected = (1 - u) * tl.resolved(i).as_dict()["elbow"] + u * tl.resolved(i + 1)["elbow"]
        assert tl.sample(t)["elbow"] == pytest.approx(expected, abs=1e-12)


@given(timelines())
def test_vectorised_and_per_sample_paths_agree(tl):
    times, q = tl.sample_uniform(50.0)
    assert times[0] == 0.0 and times[-1] <= tl.duration + 1e-12 and q.shape == (len(times), len(TREE))
    for i in range(0, len(times), max(len(times) // 20, 1)):
        assert np.allclose(tl.sample(times[i]).q, q[i], atol=1e-12)


@given(timelines(), st.floats(0, 1))
def test_a_key_made_from_a_sample_changes_nothing_there(tl, u):
    t = u * tl.duration
    if any(abs(t - k.time) < 1e-3 or k.time < t < k.departure + 1e-3 for k in tl.keys):
        return
    added = tl.add_sampled(t)
    assert len(added) == len(tl) + 1
    assert np.allclose(added.sample(t).q, tl.sample(t).q)
    assert added.keys[added.segment_at(t)].pose.is_full(TREE)


def test_masked_keys_interpolate_each_joint_from_the_keys_that_set_it():
    tl = Timeline(TREE, [
        Keyframe(0.0, full(shoulder=0.0, elbow=0.0), It.LINEAR),
        Keyframe(1.0, PartialPose(TREE, {"elbow": 1.0}), It.LINEAR),
        Keyframe(2.0, PartialPose(TREE, {"shoulder": 2.0, "elbow": 0.0}), It.LINEAR),
    ])
    # shoulder runs 0 → 2 over 2 s without noticing the elbow-only key at 1 s
    assert tl.sample(1.0)["shoulder"] == pytest.approx(1.0)
    assert tl.sample(0.5)["elbow"] == pytest.approx(0.5)
    # after the last key that sets a joint, and before the first, it is held
    assert tl.sample(5.0)["shoulder"] == 2.0 and tl.sample(-1.0)["elbow"] == 0.0


def test_joints_no_key_sets_stay_at_the_zero_pose():
    tl = Timeline(TREE, [Keyframe(0.0, PartialPose(TREE, {"elbow": 0.4}))])
    assert tl.unset_joints == ("shoulder", "lift", "wrist")
    assert tl.sample(0.3) == TREE.pose(elbow=0.4)


def test_step_holds_then_jumps_and_hold_delays_the_motion():
    tl = Timeline(TREE, [Keyframe(0.0, full(elbow=0.0), It.STEP),
                         Keyframe(1.0, full(elbow=1.0), It.EASE, 0.5),
                         Keyframe(2.5, full(elbow=0.0))])
    assert tl.sample(0.999)["elbow"] == 0.0 and tl.sample(1.0)["elbow"] == 1.0
    assert tl.sample(1.4)["elbow"] == 1.0 and tl.sample(2.0)["elbow"] == pytest.approx(0.5)
    assert tl.duration == 2.5 and tl.segment_durations == (1.0, 1.0)


def test_revolute_joints_interpolate_by_value_not_by_wrapped_angle():
    tl = Timeline(TREE, [Keyframe(0.0, full(shoulder=-2.4), It.LINEAR), Keyframe(1.0, full(shoulder=2.4))])
    assert tl.sample(0.5)["shoulder"] == pytest.approx(0.0)  # through 0, not through ±π


def test_library_references_follow_the_library():
    tl = Timeline(TREE, [Keyframe(0.0, "a"), Keyframe(1.0, full(elbow=1.0))], {"a": {"elbow": 0.2}})
    assert tl.sample(0.0)["elbow"] == 0.2
    changed = tl.with_library(tl.library.with_pose("a", {"elbow": -0.2}))
    assert changed.sample(0.0)["elbow"] == -0.2 and tl.sample(0.0)["elbow"] == 0.2
    with pytest.raises(UnknownNameError, match="pose 'b'; known: a"):
        Timeline(TREE, [Keyframe(0.0, "b")], {"a": {"elbow": 0.2}})


def test_edits_return_new_timelines():
    tl = Timeline(TREE).add_pose(0.0, {"elbow": 0.0}).add_pose(2.0, {"elbow": 1.0})
    tl = tl.add_pose(1.0, {"elbow": 0.5})
    assert [k.time for k in tl.keys] == [0.0, 1.0, 2.0]
    assert [k.time for k in tl.move(1, 1.5).keys] == [0.0, 1.5, 2.0]
    assert [k.time for k in tl.move(0, 3.0).keys] == [1.0, 2.0, 3.0]
    assert len(tl.delete(1)) == 2 and len(tl) == 3
    assert tl.set_interpolation(0, It.STEP).keys[0].interpolation is It.STEP
    held = tl.set_hold(1, 0.25)
    assert [k.time for k in held.keys] == [0.0, 1.0, 2.25] and held.segment_durations == tl.segment_durations
    assert [k.time for k in tl.set_segment_duration(0, 2.0).keys] == [0.0, 2.0, 3.0]
    assert [k.time for k in tl.scaled(2.0).keys] == [0.0, 2.0, 4.0]
    assert tl.set_pose(2, {"wrist": 1.0}).resolved(2).names == ("wrist",)
    assert tl == Timeline(TREE, tl.keys) and tl != tl.delete(0)


def test_invalid_timelines_say_what_is_wrong():
    a = Keyframe(0.0, full(), hold=1.0)
    message = r"key frame 1 at 0.5 s must come after key frame 0's time 0 s \+ hold 1 s"
    with pytest.raises(ModelError, match=message):
        Timeline(TREE, [a, Keyframe(0.5, full())])
    with pytest.raises(ModelError, match="≥ 0 s"):
        Keyframe(-1.0, full())
    with pytest.raises(ModelError, match="does not exist"):
        Timeline(TREE, [a]).delete(3)
    with pytest.raises(ModelError, match="positive number of Hz"):
        Timeline(TREE, [a]).sample_uniform(0.0)


def test_empty_timeline_samples_the_zero_pose():
    tl = Timeline(TREE)
    assert tl.duration == 0.0 and tl.sample(1.0) == TREE.zero_pose()
    times, q = tl.sample_uniform(10.0)
    assert times.tolist() == [0.0] and q.shape == (1, len(TREE))


@given(timelines(), st.integers(0, 1000))
def test_unsorted_times_sample_like_sorted_ones(tl, seed):
    times = np.random.default_rng(seed).uniform(-0.5, tl.duration + 0.5, 200)
    order = np.argsort(times)
    assert np.array_equal(tl.sample_many(times)[order], tl.sample_many(times[order]))
