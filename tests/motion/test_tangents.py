"""Key tangents: each mode's shape, continuity, editing, derivatives, and the checks on them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from robopose.errors import ModelError
from robopose.model import Arm, Joint, JointTree, Mimic
from robopose.motion import (
    Interpolation,
    Keyframe,
    PartialPose,
    Quantity,
    Tangent,
    TangentMode,
    Timeline,
    check,
    retime,
)
from tests.motion.support import TREE, capped_arm, timelines

SMOOTH = Interpolation.SMOOTH


def line(values, times=None, interpolation=SMOOTH, holds=None, joint="shoulder") -> Timeline:
    """A timeline of keys setting ``joint`` only, at ``times`` (default 0, 1, 2, …)."""
    times = times or [float(i) for i in range(len(values))]
    holds = holds or [0.0] * len(values)
    return Timeline(TREE, [Keyframe(t, PartialPose(TREE, {joint: v}), interpolation, h)
                           for t, v, h in zip(times, values, holds)])


def column(timeline: Timeline, times, joint="shoulder", derivative=0) -> np.ndarray:
    return timeline.sample_many(np.asarray(times, dtype=float), derivative)[:, TREE.index(joint)]


def one_sided(timeline: Timeline, t: float, joint="shoulder", eps=1e-6) -> tuple[float, float]:
    """The curve's slopes just before and just after ``t`` [s], from its values."""
    q = column(timeline, [t - eps, t, t + eps], joint)
    return (q[1] - q[0]) / eps, (q[2] - q[1]) / eps


# -- each mode's shape ---------------------------------------------------------------------------


@st.composite
def tangent_edits(draw, timeline: Timeline):
    """The timeline with free, aligned and vector tangents put on some of its keyed joints."""
    for index in range(len(timeline)):
        for joint in timeline.resolved(index):
            mode = draw(st.sampled_from([TangentMode.AUTO_CLAMPED] * 2 + list(TangentMode)))
            slopes = st.floats(-20.0, 20.0, allow_nan=False)
            if mode is TangentMode.FREE:
                timeline = timeline.with_tangent(index, joint, mode, draw(slopes), draw(slopes))
            elif mode is TangentMode.ALIGNED:
                timeline = timeline.with_tangent(index, joint, mode, draw(slopes))
            else:
                timeline = timeline.with_tangent(index, joint, mode)
    return timeline


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_a_segment_between_auto_clamped_keys_never_overshoots_whatever_the_other_keys(data):
    timeline = data.draw(tangent_edits(data.draw(timelines(interpolations=(SMOOTH,)))))
    for j, (name, track) in enumerate(zip(TREE.names, timeline.tracks.tracks)):
        for s in range(track.knots - 1):
            a, b = int(track.first_key[s]), int(track.last_key[s])
            if a == b or timeline[a].tangents.mode(name) is not TangentMode.AUTO_CLAMPED \
                    or timeline[b].tangents.mode(name) is not TangentMode.AUTO_CLAMPED:
                continue
            t0, t1 = float(track.times[s]), float(track.times[s + 1])
            q = timeline.sample_many(np.linspace(t0, t1, 101))[:, j]
            lo, hi = sorted((float(track.values[s]), float(track.values[s + 1])))
            assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12), (name, s, q.min(), q.max())


@settings(max_examples=60, deadline=None)
@given(timelines(interpolations=(SMOOTH,), holds=False, masked=False))
def test_all_auto_clamped_keys_stay_within_the_range_of_their_neighbours(timeline):
    times = np.linspace(0.0, timeline.duration, 400)
    q = timeline.sample_many(times)
    keys = np.array([[timeline.resolved(i)[n] for n in TREE.names]
                     for i in range(len(timeline))])
    for i, (a, b) in enumerate(zip(timeline.keys, timeline.keys[1:])):
        inside = (times >= a.time) & (times <= b.time)
        lo, hi = np.minimum(keys[i], keys[i + 1]), np.maximum(keys[i], keys[i + 1])
        assert np.all(q[inside] >= lo - 1e-12) and np.all(q[inside] <= hi + 1e-12)


def test_vector_tangents_point_at_the_neighbouring_keys():
    timeline = line([0.0, 1.0, 0.4], times=[0.0, 2.0, 2.5]).with_tangent(1, "shoulder", "vector")
    mode, slope_in, slope_out = timeline.tangents(1, "shoulder")
    assert mode is TangentMode.VECTOR
    assert slope_in == pytest.approx(0.5) and slope_out == pytest.approx(-1.2)
    before, after = one_sided(timeline, 2.0)
    assert before == pytest.approx(0.5, rel=1e-4) and after == pytest.approx(-1.2, rel=1e-4)


def test_between_two_vector_keys_the_curve_is_the_straight_line():
    timeline = line([0.0, 1.0, 3.0, 2.0])
    for i in (1, 2):
        timeline = timeline.with_tangent(i, "shoulder", TangentMode.VECTOR)
    t = np.linspace(1.0, 2.0, 21)
    assert column(timeline, t) == pytest.approx(1.0 + 2.0 * (t - 1.0), abs=1e-12)


@pytest.mark.parametrize(("mode", "slopes", "expected"), [
    (TangentMode.FREE, (1.5, -2.0), (1.5, -2.0)),
    (TangentMode.ALIGNED, (0.75, None), (0.75, 0.75)),
    (TangentMode.ALIGNED, (None, -3.0), (-3.0, -3.0)),
])
def test_free_and_aligned_keys_have_their_slopes(mode, slopes, expected):
    timeline = line([0.0, 1.0, 0.0]).with_tangent(1, "shoulder", mode, *slopes)
    assert timeline.tangents(1, "shoulder") == (mode, *expected)
    before, after = one_sided(timeline, 1.0)
    assert (before, after) == pytest.approx(expected, rel=1e-4)
    v = column(timeline, [1.0 - 1e-9, 1.0], derivative=1)  # exact derivatives agree
    assert v == pytest.approx(expected, rel=1e-6)
    assert column(timeline, [0.0, 1.0, 2.0]) == pytest.approx([0.0, 1.0, 0.0], abs=0)  # keys hit


@settings(max_examples=40, deadline=None)
@given(st.floats(-10, 10), st.floats(0.1, 3.0), st.floats(0.1, 3.0), st.floats(-1, 1), st.floats(-1, 1))
def test_an_aligned_key_is_c1(slope, h0, h1, v1, v2):
    timeline = line([0.0, v1, v2], times=[0.0, h0, h0 + h1]).with_tangent(1, "shoulder", "aligned", slope)
    v = column(timeline, [h0 - 1e-12, h0], derivative=1)
    assert v[0] == pytest.approx(v[1], rel=1e-6, abs=1e-6) and v[1] == pytest.approx(slope, abs=1e-9)
    q = column(timeline, [h0 - 1e-9, h0, h0 + 1e-9])
    assert abs(q[0] - q[1]) < 1e-6 and abs(q[2] - q[1]) < 1e-6


def test_a_free_key_may_have_a_corner():
    timeline = line([0.0, 1.0, 0.0]).with_tangent(1, "shoulder", "free", 2.0, 0.5)
    before, after = one_sided(timeline, 1.0)
    assert before == pytest.approx(2.0, rel=1e-4) and after == pytest.approx(0.5, rel=1e-4)


def test_a_free_tangent_can_overshoot_the_keys_it_lies_between():
    timeline = line([0.0, 1.0, 0.0]).with_tangent(1, "shoulder", "free", 4.0, 4.0)
    assert column(timeline, np.linspace(1.0, 2.0, 101)).max() > 1.2


def test_tangents_shape_only_smooth_sides_and_are_kept_on_the_others():
    linear = line([0.0, 1.0, 3.0], interpolation=Interpolation.LINEAR)
    edited = linear.with_tangent(1, "shoulder", "free", 5.0, -5.0)
    t = np.linspace(0.0, 2.0, 41)
    assert column(edited, t) == pytest.approx(column(linear, t), abs=0)
    assert edited.tangents(1, "shoulder") == (TangentMode.FREE, 1.0, 2.0)  # the curve's slopes
    smooth = edited.set_interpolation(0, SMOOTH).set_interpolation(1, SMOOTH)
    assert smooth.tangents(1, "shoulder") == (TangentMode.FREE, 5.0, -5.0)


def test_auto_clamped_slopes_are_reported_for_the_graph_view():
    timeline = line([0.0, 1.0, 3.0], times=[0.0, 1.0, 2.0], holds=[0.0, 0.5, 0.0])
    mode, slope_in, slope_out = timeline.tangents(1, "shoulder")
    assert mode is TangentMode.AUTO_CLAMPED
    assert slope_in == 0.0 and slope_out == 0.0  # a hold beside: at rest
    timeline = line([0.0, 1.0, 3.0])
    expected = 2 * 1.0 * 2.0 / (1.0 + 2.0)  # Fritsch–Butland: harmonic mean of the secants
    assert timeline.tangents(1, "shoulder") == pytest.approx((TangentMode.AUTO_CLAMPED, expected, expected))
    assert timeline.tangents(0, "shoulder")[1] == 0.0  # nothing arrives at the first key


def test_a_hold_splits_the_in_and_out_sides():
    timeline = line([0.0, 1.0, 0.0], times=[0.0, 1.0, 3.0], holds=[0.0, 1.0, 0.0])
    timeline = timeline.with_tangent(1, "shoulder", "free", 0.5, -0.25)
    assert one_sided(timeline, 1.0)[0] == pytest.approx(0.5, rel=1e-4)
    assert one_sided(timeline, 2.0)[1] == pytest.approx(-0.25, rel=1e-4)
    assert column(timeline, [1.0, 1.5, 2.0]) == pytest.approx([1.0, 1.0, 1.0], abs=0)


# -- editing ---------------------------------------------------------------------------------------


def test_switching_to_free_keeps_the_curve():
    timeline = line([0.0, 1.0, 3.0, 2.0])
    t = np.linspace(0.0, 3.0, 61)
    free = timeline.with_tangent(1, "shoulder", "free")
    assert column(free, t) == pytest.approx(column(timeline, t), abs=1e-12)
    free = free.with_tangent(2, "shoulder", "free", in_slope=0.5)  # the out side stays
    after = np.linspace(2.0, 3.0, 21)
    assert column(free, after) == pytest.approx(column(timeline, after), abs=1e-12)
    assert free.tangents(2, "shoulder").in_slope == 0.5
    assert free.tangents(2, "shoulder").out_slope == timeline.tangents(2, "shoulder").out_slope


def test_switching_to_aligned_takes_the_mean_of_the_sides_with_a_segment():
    vector = line([0.0, 1.0, 3.0]).with_tangent(1, "shoulder", "vector")
    assert vector.with_tangent(1, "shoulder", "aligned").tangents(1, "shoulder") == \
        (TangentMode.ALIGNED, 1.5, 1.5)
    end = line([0.0, 1.0]).with_tangent(0, "shoulder", "vector").with_tangent(0, "shoulder", "aligned")
    assert end.tangents(0, "shoulder")[2] == pytest.approx(1.0)  # only the out side has a segment


def test_back_to_auto_clamped_removes_the_tangent():
    timeline = line([0.0, 1.0, 3.0])
    edited = timeline.with_tangent(1, "shoulder", "free", 1.0, 1.0)
    assert edited != timeline and edited[1].tangents
    back = edited.with_tangent(1, "shoulder", "auto_clamped")
    assert back == timeline and not back[1].tangents


@pytest.mark.parametrize(("args", "message"), [
    ((0, "elbow", "free", 1.0, 1.0), "does not set joint 'elbow'"),
    ((0, "knee", "vector"), "unknown joint 'knee'"),
    ((5, "shoulder", "vector"), "key frame 5 does not exist"),
    ((1, "shoulder", "vector", 1.0), "takes no slopes"),
    ((1, "shoulder", "aligned", 1.0, 2.0), "one slope on both sides"),
    ((1, "shoulder", "free", math.nan, 1.0), "finite number"),
    ((1, "shoulder", "bezier"), "unknown tangent mode 'bezier'"),
])
def test_bad_tangent_edits_are_refused(args, message):
    with pytest.raises(ModelError, match=message):
        line([0.0, 1.0, 0.0]).with_tangent(*args)


def test_a_follower_has_no_tangents():
    tree = JointTree([Joint("a", lower=-1, upper=1),
                      Joint("b", "a", origin_xyz=(0.1, 0, 0), lower=-3, upper=3, mimic=Mimic("a", 2.0))])
    timeline = Timeline(tree, [Keyframe(0, PartialPose(tree, {"a": 0.0})),
                               Keyframe(1, PartialPose(tree, {"a": 1.0}))])
    with pytest.raises(ModelError, match="'b' follows 'a'"):
        timeline.with_tangent(0, "b", "vector")
    timeline = timeline.with_tangent(1, "a", "free", 0.5, 0.0)
    v = timeline.sample_many([0.999999], derivative=1)[0]
    assert v[1] == pytest.approx(2.0 * v[0]) and v[0] == pytest.approx(0.5, rel=1e-4)


def test_a_tangent_of_a_joint_the_key_no_longer_sets_is_dropped():
    timeline = Timeline(TREE, [Keyframe(0, PartialPose(TREE, {"shoulder": 0.0, "elbow": 0.0})),
                               Keyframe(1, PartialPose(TREE, {"shoulder": 1.0, "elbow": 1.0})),
                               Keyframe(2, PartialPose(TREE, {"shoulder": 0.0, "elbow": 0.0}))])
    timeline = timeline.with_tangent(1, "elbow", "free", 1.0, 1.0).with_tangent(1, "shoulder", "vector")
    masked = timeline.set_pose(1, {"shoulder": 1.0})
    assert dict(masked[1].tangents) == {"shoulder": Tangent.vector()}
    stray = Keyframe(0, PartialPose(TREE, {"lift": 0.1}), tangents={"elbow": Tangent.vector()})
    assert Timeline(TREE, [stray])[0].tangents == {}


def test_moving_a_key_keeps_its_slopes_and_scaling_keeps_the_shape():
    timeline = line([0.0, 1.0, 0.0]).with_tangent(1, "shoulder", "free", 2.0, -1.0)
    moved = timeline.move(1, 1.5)
    assert moved.tangents(1, "shoulder") == (TangentMode.FREE, 2.0, -1.0)
    slower = timeline.scaled(2.0)
    assert slower.tangents(1, "shoulder") == (TangentMode.FREE, 1.0, -0.5)
    t = np.linspace(0.0, 2.0, 33)
    assert column(slower, 2.0 * t) == pytest.approx(column(timeline, t), abs=1e-12)


def test_stretching_one_segment_keeps_every_segments_shape_with_keep_shapes():
    timeline = line([0.0, 1.0, 0.0]).with_tangent(1, "shoulder", "free", 2.0, -1.0)
    stretched = timeline.with_segment_durations([1.0, 4.0], keep_shapes=True)
    assert stretched.tangents(1, "shoulder") == (TangentMode.FREE, 2.0, -0.25)
    u = np.linspace(0.0, 1.0, 21)
    assert column(stretched, 1.0 + 4.0 * u) == pytest.approx(column(timeline, 1.0 + u), abs=1e-12)
    aligned = line([0.0, 1.0, 0.0]).with_tangent(1, "shoulder", "aligned", 2.0)
    slower = aligned.with_segment_durations([2.0, 4.0], keep_shapes=True)
    assert slower.tangents(1, "shoulder")[1:] == (0.5, 0.5)
    assert timeline.with_segment_durations([1.0, 4.0]).tangents(1, "shoulder")[2] == -1.0


# -- derivatives -----------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_velocity_and_acceleration_are_the_derivatives_of_the_samples(data):
    timeline = data.draw(tangent_edits(data.draw(timelines(holds=True))))
    t = np.linspace(0.0, timeline.duration, 7)[1:-1] + 1e-4
    q, v, a = timeline.sample_derivatives(t)
    eps = 1e-6
    assert np.array_equal(q, timeline.sample_many(t))
    fd_v = (timeline.sample_many(t + eps) - q) / eps
    fd_a = (timeline.sample_many(t + eps, derivative=1) - v) / eps
    for j, track in enumerate(timeline.tracks.tracks):
        clear = np.array([np.all(np.abs(track.times - x) > 10 * eps) for x in t])  # no knot between
        assert fd_v[clear, j] == pytest.approx(v[clear, j], rel=1e-3, abs=1e-3)
        assert fd_a[clear, j] == pytest.approx(a[clear, j], rel=1e-3, abs=1e-2)


def test_derivatives_are_zero_outside_the_keys_and_on_holds():
    timeline = line([0.0, 1.0], times=[1.0, 2.0], holds=[0.5, 0.0], interpolation=Interpolation.LINEAR)
    v = column(timeline, [0.0, 1.2, 1.6, 2.0, 3.0], derivative=1)
    assert list(v) == [0.0, 0.0, 2.0, 0.0, 0.0]
    with pytest.raises(ModelError, match="derivative must be 0"):
        timeline.sample_many([0.0], derivative=3)


# -- limits: the pre-flight and the retime ---------------------------------------------------------


def test_the_preflight_catches_an_overshoot_past_a_limit():
    arm = capped_arm(velocity=50.0, acceleration=None)
    timeline = line([0.0, 2.4, 0.0], times=[0.0, 1.0, 2.0])  # upper limit 2.5 rad
    assert check(arm, timeline).ok
    over = timeline.with_tangent(1, "shoulder", "aligned", 4.0)
    report = check(arm, over)
    positions = [e for e in report.excesses if e.quantity is Quantity.POSITION]
    assert not report.ok and [e.joint for e in positions] == ["shoulder"]
    assert positions[0].value > 2.5 and 1.0 < positions[0].time < 2.0
    assert column(over, [positions[0].time])[0] == pytest.approx(positions[0].value)


def test_retime_slows_a_steep_free_tangent_down_to_the_cap():
    arm = capped_arm(velocity=2.0, acceleration=None)
    timeline = line([0.0, 1.0, 0.0], times=[0.0, 1.0, 2.0]).with_tangent(1, "shoulder", "free", 4.0, -4.0)
    assert not check(arm, timeline).ok
    result = retime(arm, timeline)
    assert result.ok, result.report.format()
    mode, slope_in, slope_out = result.timeline.tangents(1, "shoulder")
    assert mode is TangentMode.FREE and abs(slope_in) <= 2.0 and abs(slope_out) <= 2.0
    assert [k.pose for k in result.timeline.keys] == [k.pose for k in timeline.keys]


def test_extreme_values_with_a_free_tangent_sample_finite():
    big = 1e300
    timeline = line([-big, big, -big]).with_tangent(1, "shoulder", "free", 1e308, -1e308)
    q = column(timeline, np.linspace(0.0, 2.0, 101))
    assert np.all(np.isfinite(q))


def test_arm_caps_for_the_graph_view_come_from_the_arm():
    arm: Arm = capped_arm(velocity=1.0)
    cap = {s.joint: s.velocity_cap for s in arm.servos}
    timeline = line([0.0, 2.0], times=[0.0, 1.0], interpolation=Interpolation.LINEAR)
    v = column(timeline, np.linspace(0.0, 0.99, 10), derivative=1)
    assert np.all(v > cap["shoulder"])  # the excess the view shades, with the pre-flight's verdict
    assert not check(arm, timeline).ok


def test_shaped_sides_say_where_a_tangent_acts():
    timeline = Timeline(TREE, [
        Keyframe(0.0, PartialPose(TREE, {"shoulder": 0.0})),
        Keyframe(1.0, PartialPose(TREE, {"shoulder": 1.0}), Interpolation.LINEAR),
        Keyframe(2.0, PartialPose(TREE, {"elbow": 1.0})),  # masked: shoulder passes through
        Keyframe(3.0, PartialPose(TREE, {"shoulder": 0.0})),
    ])
    assert timeline.shaped_sides(0, "shoulder") == (False, True)  # nothing arrives at the first key
    assert timeline.shaped_sides(1, "shoulder") == (True, False)  # it leaves along a line
    assert timeline.shaped_sides(3, "shoulder") == (False, False)  # arrives along key 1's line
    with pytest.raises(ModelError, match="does not set joint 'shoulder'"):
        timeline.shaped_sides(2, "shoulder")


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(-1e308, 1e308), min_size=2, max_size=5),
       st.lists(st.sampled_from([1e-6, 0.01, 1.0, 1e6]), min_size=4, max_size=4),
       st.lists(st.tuples(st.sampled_from(list(TangentMode)), st.floats(-1e308, 1e308),
                          st.floats(-1e308, 1e308)), min_size=5, max_size=5))
@example([0.0, 1.0, 0.0], [1e6] * 4,  # a reach past the largest float
         [(TangentMode.VECTOR, 0, 0), (TangentMode.FREE, 1e308, -1e308)] + [(TangentMode.VECTOR, 0, 0)] * 3)
def test_samples_stay_finite_with_any_finite_values_and_slopes(values, gaps, tangents):
    times = [0.0]
    for gap in gaps[: len(values) - 1]:
        times.append(times[-1] + gap)
    timeline = line(values, times=times)
    for i, (mode, a, b) in enumerate(tangents[: len(values)]):
        slopes = {TangentMode.FREE: (a, b), TangentMode.ALIGNED: (a, None)}.get(mode, (None, None))
        timeline = timeline.with_tangent(i, "shoulder", mode, *slopes)
    q = column(timeline, np.linspace(0.0, times[-1], 201))
    assert np.all(np.isfinite(q))
    assert column(timeline, times) == pytest.approx(values, rel=1e-12, abs=1e-15)  # keys are hit


def test_joint_keys_are_the_keys_of_a_joints_curve():
    timeline = Timeline(TREE, [Keyframe(0.0, PartialPose(TREE, {"shoulder": 0.0, "lift": 0.1})),
                               Keyframe(1.0, PartialPose(TREE, {"lift": 0.2})),
                               Keyframe(2.0, PartialPose(TREE, {"shoulder": 1.0}))])
    assert timeline.joint_keys("shoulder") == (0, 2) and timeline.joint_keys("lift") == (0, 1)
    assert timeline.joint_keys("wrist") == ()
    assert [timeline.tangents(i, "shoulder").mode for i in timeline.joint_keys("shoulder")] == \
        [TangentMode.AUTO_CLAMPED] * 2
    with pytest.raises(ModelError, match="unknown joint 'knee'"):
        timeline.joint_keys("knee")


@pytest.mark.parametrize("value", [1.0, -1.0])
def test_a_sample_an_ulp_from_a_knot_stays_within_its_segment(value):
    # Joints' knots share one shifted time axis; a query an ulp from a knot of a later joint
    # can round into the neighbouring segment, whose line must not be extrapolated past its end.
    keys = [Keyframe(0.0, PartialPose(TREE, {"elbow": 0.0}), Interpolation.LINEAR, 1.0),
            Keyframe(1.0 + 1e-6, PartialPose(TREE, {"elbow": value}), Interpolation.LINEAR)]
    timeline = Timeline(TREE, keys)
    edges = [0.0, 1.0, 1.0 + 1e-6]
    t = np.array(sorted(edges + [math.nextafter(e, math.inf) for e in edges]
                        + [math.nextafter(e, -math.inf) for e in edges]))
    q = column(timeline, t, joint="elbow")
    assert np.all(q >= min(0.0, value)) and np.all(q <= max(0.0, value))
    assert list(q) == [timeline.sample(x)["elbow"] for x in t]  # as the per-sample path
