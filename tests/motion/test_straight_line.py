"""Straight-line segments: the effector on the line at every sample, or a located failure."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robopose.config import load_arm
from robopose.errors import ModelError
from robopose.model import Effector, Joint, JointKind, JointTree
from robopose.model.kinematics import forward, joint_frames
from robopose.motion import Animation, Interpolation, Keyframe, PartialPose, Timeline, cartesian, check
from robopose.motion.cartesian import (
    LINE_TOLERANCE,
    LinePath,
    PathError,
    PathFailure,
    StraightPaths,
    time_law,
)
from robopose.motion.turns import Turn, base_axis, pitch_directions
from tests.helpers import CONFIGS

_BUNDLED = load_arm(CONFIGS / "openmanipulator_x.yaml")
# The gripper's point alone: these lines cross the arm's vertical plane, where its four joints
# cannot hold the gripper's direction (the config's effector axis) as it turns; lines that turn
# a direction or a frame are tested below on arms that can.
OMX = replace(_BUNDLED, tree=JointTree(_BUNDLED.tree.joints,
                                       [replace(e, axis=None) for e in _BUNDLED.tree.effectors]))
ARM4 = ("joint1", "joint2", "joint3", "joint4")


def six_dof(**frame) -> JointTree:
    """A 6-DOF arm: base yaw, shoulder and elbow pitch, a roll-pitch-roll wrist, a tool point
    (with ``frame``: the tool's ``axis`` or ``rpy``)."""
    y, x, z = (0, 1, 0), (1, 0, 0), (0, 0, 1)
    joints = [
        Joint("base", None, JointKind.REVOLUTE, z, (0, 0, 0.1), lower=-3.0, upper=3.0),
        Joint("shoulder", "base", JointKind.REVOLUTE, y, (0, 0, 0.05), lower=-2.0, upper=2.0),
        Joint("elbow", "shoulder", JointKind.REVOLUTE, y, (0.25, 0, 0), lower=-2.5, upper=2.5),
        Joint("roll1", "elbow", JointKind.REVOLUTE, x, (0.1, 0, 0), lower=-3.0, upper=3.0),
        Joint("pitch", "roll1", JointKind.REVOLUTE, y, (0.1, 0, 0), lower=-2.0, upper=2.0),
        Joint("roll2", "pitch", JointKind.REVOLUTE, x, (0.05, 0, 0), lower=-3.0, upper=3.0),
    ]
    return JointTree(joints, [Effector("tool", "roll2", (0.06, 0.0, 0.02), **frame)])


def animation(tree: JointTree, a: dict, b: dict, effector: str, duration: float = 2.0,
              interpolation: Interpolation = Interpolation.EASE, extra: tuple = ()) -> Animation:
    keys = [Keyframe(0.0, PartialPose(tree, a), interpolation),
            Keyframe(duration, PartialPose(tree, b)), *extra]
    return Animation("arm.yaml", Timeline(tree, keys), paths=StraightPaths.of({0: LinePath(effector)}))


def line_distances(anim: Animation, effector: str, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """(distance from the line [m], fraction along it) of every sample at ``rate`` in segment 0."""
    tree = anim.tree
    t0, t1 = anim.timeline[0].departure, anim.timeline[1].time
    a, b = (forward(tree, anim.timeline.sample(t))[effector] for t in (t0, t1))
    times, q = anim.sample_uniform(rate)
    inside = (times >= t0) & (times <= t1)
    points = np.array([forward(tree, row)[effector] for row in q[inside]])
    length2 = float(np.dot(b - a, b - a))
    u = (points - a) @ (b - a) / length2 if length2 > 0 else np.zeros(len(points))
    off = np.linalg.norm(points - (a + np.clip(u, 0, 1)[:, None] * (b - a)), axis=1)
    return off, u


OMX_A = {"joint1": 0.6, "joint2": -0.2, "joint3": 0.1, "joint4": 1.0}
OMX_B = {"joint1": -0.6, "joint2": 0.2, "joint3": 0.2, "joint4": 0.95}


@pytest.mark.parametrize("rate", [100.0, 250.0, 1000.0, 37.0])
def test_omx_effector_stays_on_the_line_at_every_sample(rate):
    anim = animation(OMX.tree, OMX_A, OMX_B, "end_effector")
    off, u = line_distances(anim, "end_effector", rate)
    assert off.max() <= LINE_TOLERANCE * OMX.tree.reach
    assert np.all(np.diff(u) >= -1e-9)  # it moves one way along the line
    assert u[0] == pytest.approx(0.0, abs=1e-9) and u[-1] == pytest.approx(1.0, abs=1e-9)
    # the keys are reached exactly: no jump where the straight segment meets the rest
    np.testing.assert_array_equal(anim.sample(0.0).q, anim.timeline.sample(0.0).q)
    np.testing.assert_allclose(anim.sample(2.0).q, anim.timeline.sample(2.0).q, atol=1e-12)


def test_six_dof_tool_stays_on_the_line_and_arrives_at_the_key_pose():
    tree = six_dof()
    a = {"base": 0.4, "shoulder": -0.6, "elbow": 1.2, "roll1": 0.3, "pitch": 0.8, "roll2": -0.5}
    b = {"base": -0.5, "shoulder": -0.2, "elbow": 0.7, "roll1": -0.4, "pitch": 1.1, "roll2": 0.6}
    anim = animation(tree, a, b, "tool", duration=1.5)
    for rate in (100.0, 400.0):
        off, _ = line_distances(anim, "tool", rate)
        assert off.max() <= LINE_TOLERANCE * tree.reach
    # the redundant wrist follows the timeline into the next key's pose, not another one
    np.testing.assert_allclose(anim.sample(1.49).q, anim.timeline.sample(1.49).q, atol=0.05)


def test_linear_key_moves_at_a_constant_rate_along_the_line():
    anim = animation(OMX.tree, OMX_A, OMX_B, "end_effector", interpolation=Interpolation.LINEAR)
    off, u = line_distances(anim, "end_effector", 100.0)
    assert off.max() <= LINE_TOLERANCE * OMX.tree.reach
    a, b = (forward(OMX.tree, anim.timeline.sample(t))["end_effector"] for t in (0.0, 2.0))
    slack = 2 * LINE_TOLERANCE * OMX.tree.reach / np.linalg.norm(b - a)  # each end within the tolerance
    np.testing.assert_allclose(np.diff(u), 1 / 200, atol=slack)


def test_joints_off_the_chain_follow_their_own_tracks():
    extra = (Keyframe(3.0, PartialPose(OMX.tree, {"gripper": 0.015})),)
    a = {**OMX_A, "gripper": 0.0}
    anim = animation(OMX.tree, a, OMX_B, "end_effector", extra=extra)
    times, q = anim.sample_uniform(100.0)
    g = OMX.tree.index("gripper")
    np.testing.assert_allclose(q[:, g], anim.timeline.sample_many(times)[:, g])
    assert not np.allclose(q[:, :4], anim.timeline.sample_many(times)[:, :4])


values = st.floats(-1.0, 1.0, allow_nan=False)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.tuples(*[values] * 4), st.tuples(*[values] * 4))
def test_any_line_is_followed_within_the_tolerance_or_refused(a, b):
    """Lines between random in-limit poses: on the line at every sample, or a PathError."""
    pa, pb = dict(zip(ARM4, a)), dict(zip(ARM4, b))
    pb["joint1"] = pa["joint1"] + 0.3 * pb["joint1"]
    anim = animation(OMX.tree, pa, pb, "end_effector", duration=1.0)
    try:
        off, _ = line_distances(anim, "end_effector", 130.0)
    except PathError as exc:
        assert 0.0 <= exc.time <= 1.0 and 0.0 <= exc.distance <= exc.length + 1e-12
        return
    assert off.max() <= LINE_TOLERANCE * OMX.tree.reach


def test_a_line_out_of_reach_fails_with_its_time_and_distance():
    a = dict(zip(ARM4, (0.663, 0.918, 0.328, -0.369)))
    b = dict(zip(ARM4, (0.649, -1.421, -0.204, -0.335)))
    anim = animation(OMX.tree, a, b, "end_effector")
    with pytest.raises(PathError) as caught:
        anim.sample_uniform(100.0)
    exc = caught.value
    assert exc.failure is PathFailure.UNREACHABLE
    assert 0.5 < exc.time < 1.5 and 0.1 < exc.distance < exc.length
    assert exc.residual > LINE_TOLERANCE * OMX.tree.reach
    assert f"at {exc.time:.3f} s, {exc.distance:.4f} m along the" in str(exc)
    assert "leaves the reachable space" in str(exc)


def test_a_line_through_a_branch_flip_fails_by_the_continuity_rule():
    # from the front to behind the base, passing 1 mm beside its axis: joint1 must spin round
    a = {"joint1": 0.02, "joint2": -1.2, "joint3": 0.3, "joint4": 0.0}
    b = {"joint1": 3.0, "joint2": -1.2, "joint3": 0.3, "joint4": 0.0}
    anim = animation(OMX.tree, a, b, "end_effector")
    with pytest.raises(PathError) as caught:
        anim.sample(1.0)
    exc = caught.value
    assert exc.failure is PathFailure.DISCONTINUOUS and exc.joint == "joint1"
    assert abs(exc.step) > cartesian.MAX_STEP
    assert 0.0 < exc.distance < exc.length
    assert "joint1 would flip" in str(exc) and f"at {exc.time:.3f} s" in str(exc)


def test_sampling_again_interpolates_and_never_solves_again(monkeypatch):
    calls = []

    def counted(solver):
        def call(*args, **kwargs):
            calls.append(solver.__name__)
            return solver(*args, **kwargs)
        return call

    for name in ("solve_batch", "solve_sample"):
        monkeypatch.setattr(cartesian, name, counted(getattr(cartesian, name)))
    anim = animation(OMX.tree, OMX_A, {**OMX_B, "joint4": 0.9}, "end_effector", duration=1.7)
    anim.sample_uniform(100.0)
    solved = len(calls)
    assert "solve_batch" in calls  # the grid, all samples at once
    for rate in (30.0, 100.0, 1000.0):
        anim.sample_uniform(rate)
    for t in np.linspace(0, 1.7, 50):
        anim.sample(float(t))
    assert len(calls) == solved


def test_the_pre_flight_checks_the_straight_samples():
    anim = animation(OMX.tree, OMX_A, OMX_B, "end_effector")
    report = check(OMX, anim, 100.0)
    plain = check(OMX, anim.timeline, 100.0)
    _, q = anim.sample_uniform(100.0)
    summary = {s.joint: s for s in report.joints}
    j2 = OMX.tree.index("joint2")
    assert summary["joint2"].lowest == pytest.approx(q[:, j2].min())
    assert summary["joint2"].lowest != pytest.approx({s.joint: s for s in plain.joints}["joint2"].lowest)


def test_a_path_needs_its_segment_and_a_known_effector():
    tl = Timeline(OMX.tree, [Keyframe(0.0, PartialPose(OMX.tree, OMX_A)),
                             Keyframe(1.0, PartialPose(OMX.tree, OMX_B))])
    with pytest.raises(Exception, match="needs key frames 1 and 2"):
        Animation("a.yaml", tl, paths=StraightPaths.of({1: LinePath("end_effector")}))
    with pytest.raises(Exception, match="unknown effector 'hand'; the arm's effectors: end_effector"):
        Animation("a.yaml", tl, paths=StraightPaths.of({0: LinePath("hand")}))
    anim = Animation("a.yaml", tl, paths=StraightPaths.of({0: LinePath("end_effector")}))
    assert not anim.with_timeline(tl.delete(1)).paths
    assert anim.with_timeline(tl.scaled(2.0)).paths == anim.paths
    assert not anim.with_timeline(tl.set_interpolation(0, Interpolation.STEP)).paths


SIX_A = {"base": 0.4, "shoulder": -0.6, "elbow": 1.2, "roll1": 0.3, "pitch": 0.8, "roll2": -0.5}
SIX_B = {"base": -0.5, "shoulder": -0.2, "elbow": 0.7, "roll1": -0.4, "pitch": 1.1, "roll2": 0.6}


def placements(anim: Animation, effector: str, rate: float):
    """(times, points (T, 3), axes (T, 3), frames (T, 3, 3)) of segment 0's samples at ``rate``."""
    tree = anim.tree
    eff = tree.effector(effector)
    joint = tree.index(eff.joint)
    local = np.array(eff.rotation).reshape(3, 3)
    t0, t1 = anim.timeline[0].departure, anim.timeline[1].time
    times, q = anim.sample_uniform(rate)
    inside = (times >= t0) & (times <= t1)
    frames = [joint_frames(tree, row)[joint] for row in q[inside]]
    points = np.array([f[:3, :3] @ eff.point + f[:3, 3] for f in frames])
    axes = np.array([f[:3, :3] @ np.array(eff.direction) for f in frames])
    return times[inside], points, axes, np.array([f[:3, :3] @ local for f in frames])


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.arccos(np.clip((np.trace(a.T @ b) - 1) / 2, -1, 1)))


@pytest.mark.parametrize("rate", [100.0, 350.0])
def test_a_frame_turns_at_a_constant_rate_while_the_point_runs_the_line(rate):
    tree = six_dof(rpy=(0.0, 0.2, 0.0))
    anim = animation(tree, SIX_A, SIX_B, "tool", duration=1.5)
    times, points, _, frames = placements(anim, "tool", rate)
    r0, r1 = frames[0], frames[-1]
    total = _angle(r0, r1)
    assert total > 0.5  # a real turn
    s = time_law(Interpolation.EASE, times / 1.5)
    for k in range(len(times)):
        expected = points[0] + s[k] * (points[-1] - points[0])
        assert np.linalg.norm(points[k] - expected) <= LINE_TOLERANCE * tree.reach
        # the slerp: rotated about one fixed axis by the fraction s of the whole angle
        assert _angle(r0, frames[k]) == pytest.approx(s[k] * total, abs=LINE_TOLERANCE)
        assert _angle(frames[k], r1) == pytest.approx((1 - s[k]) * total, abs=LINE_TOLERANCE)


def test_a_direction_turns_in_its_plane_at_a_constant_rate():
    tree = six_dof(axis=(1.0, 0.0, 0.0))
    anim = animation(tree, SIX_A, SIX_B, "tool", duration=1.5)
    times, points, axes, _ = placements(anim, "tool", 200.0)
    total = float(np.arccos(axes[0] @ axes[-1]))
    normal = np.cross(axes[0], axes[-1]) / np.sin(total)
    s = time_law(Interpolation.EASE, times / 1.5)
    assert np.abs(axes @ normal).max() <= LINE_TOLERANCE  # in the plane of the two keys' axes
    np.testing.assert_allclose(np.arccos(np.clip(axes @ axes[0], -1, 1)), s * total, atol=LINE_TOLERANCE)
    off = np.linalg.norm(points - (points[0] + s[:, None] * (points[-1] - points[0])), axis=1)
    assert off.max() <= LINE_TOLERANCE * tree.reach


def _omx_with_axis() -> JointTree:
    tree = OMX.tree
    effectors = [Effector(e.name, e.joint, e.point, axis=(1.0, 0.0, 0.0)) if e.name == "end_effector"
                 else e for e in tree.effectors]
    return JointTree(tree.joints, effectors)


def test_the_omx_keeps_its_gripper_direction_on_a_line_in_its_own_plane():
    tree = _omx_with_axis()
    down = {"joint1": 0.6, "joint2": 0.2, "joint3": 0.2, "joint4": 0.95}
    anim = animation(tree, OMX_A, down, "end_effector")
    _, points, axes, _ = placements(anim, "end_effector", 100.0)
    total = float(np.arccos(axes[0] @ axes[-1]))
    s = time_law(Interpolation.EASE, np.linspace(0, 1, len(axes)))
    off = np.linalg.norm(points - (points[0] + s[:, None] * (points[-1] - points[0])), axis=1)
    assert off.max() <= LINE_TOLERANCE * tree.reach
    np.testing.assert_allclose(np.arccos(np.clip(axes @ axes[0], -1, 1)), s * total, atol=LINE_TOLERANCE)


def test_the_omx_cannot_turn_its_gripper_across_and_says_so_or_goes_free():
    tree = _omx_with_axis()
    anim = animation(tree, OMX_A, OMX_B, "end_effector")
    with pytest.raises(PathError) as caught:
        anim.sample(1.0)
    exc = caught.value  # four joints cannot hold the point on the line and the axis on its turn
    assert exc.failure is PathFailure.UNREACHABLE and exc.time < 0.1
    assert exc.residual > LINE_TOLERANCE * tree.reach or exc.angle > LINE_TOLERANCE
    assert "(turning its direction)" in str(exc) and "° off its turn" in str(exc)
    assert "turn: pitch can follow it" in str(exc)
    free = Animation("arm.yaml", anim.timeline,
                     paths=StraightPaths.of({0: LinePath("end_effector", Turn.FREE)}))
    off, _ = line_distances(free, "end_effector", 100.0)
    assert off.max() <= LINE_TOLERANCE * tree.reach


def _pitch_and_lean(points: np.ndarray, axes: np.ndarray, origin: np.ndarray, up: np.ndarray):
    """Each sample's axis angle within the arm's plane at its point, and out of it [rad]."""
    out = []
    for p, d in zip(points, axes):
        radial = (p - origin) - ((p - origin) @ up) * up
        radial /= np.linalg.norm(radial)
        out.append((np.arctan2(d @ up, d @ radial), np.arcsin(np.clip(d @ np.cross(up, radial), -1, 1))))
    return np.array(out).T


def test_a_pitch_turn_holds_the_omx_gripper_s_tilt_as_the_base_turns_across():
    """The line across that four joints cannot run with their gripper's direction slerped: the
    gripper's angle in the arm's plane turns evenly from the first key's to the second's and the
    gripper never leans out of that plane."""
    tree = _omx_with_axis()
    anim = Animation("arm.yaml", animation(tree, OMX_A, OMX_B, "end_effector").timeline,
                     paths=StraightPaths.of({0: LinePath("end_effector", Turn.PITCH)}))
    off, _ = line_distances(anim, "end_effector", 100.0)
    assert off.max() <= LINE_TOLERANCE * tree.reach
    _, points, axes, _ = placements(anim, "end_effector", 100.0)
    origin, up = base_axis(tree, "end_effector")
    np.testing.assert_allclose(up, (0.0, 0.0, 1.0))
    pitch, lean = _pitch_and_lean(points, axes, origin, up)
    s = time_law(Interpolation.EASE, np.linspace(0, 1, len(axes)))
    np.testing.assert_allclose(pitch, pitch[0] + s * (pitch[-1] - pitch[0]), atol=LINE_TOLERANCE)
    np.testing.assert_allclose(lean, 0.0, atol=1e-9)
    assert abs(pitch[-1] - pitch[0]) > 0.05  # the keys' tilts differ: the turn is not trivial


def test_a_pitch_turn_in_the_arm_s_own_plane_is_the_direction_turn():
    tree = _omx_with_axis()
    down = {"joint1": 0.6, "joint2": 0.2, "joint3": 0.2, "joint4": 0.95}
    timeline = animation(tree, OMX_A, down, "end_effector").timeline
    times = np.linspace(0.0, 2.0, 41)
    sampled = {turn: Animation("arm.yaml", timeline, paths=StraightPaths.of(
        {0: LinePath("end_effector", turn)})).sample_many(times) for turn in (Turn.PITCH, Turn.DIRECTION)}
    np.testing.assert_allclose(sampled[Turn.PITCH], sampled[Turn.DIRECTION], atol=1e-6)


def test_pitch_directions_start_and_end_on_the_keys_and_lean_evenly():
    rng = np.random.default_rng(5)
    origin, up = np.array([0.01, 0.0, 0.05]), np.array([0.0, 0.0, 1.0])
    for _ in range(20):
        p0, p1 = rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.3, 0.3, 3)
        d0, d1 = (v / np.linalg.norm(v) for v in rng.normal(size=(2, 3)))
        s = np.linspace(0.0, 1.0, 11)
        points = p0 + s[:, None] * (p1 - p0)
        out = pitch_directions(points, origin, up, (p0, d0), (p1, d1), s)
        np.testing.assert_allclose(out[0], d0, atol=1e-12)
        np.testing.assert_allclose(out[-1], d1, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0, atol=1e-12)
        _, lean = _pitch_and_lean(points, out, origin, up)
        np.testing.assert_allclose(lean, lean[0] + s * (lean[-1] - lean[0]), atol=1e-9)


def test_a_point_on_the_base_axis_keeps_the_plane_of_the_sample_before():
    origin, up = np.zeros(3), np.array([0.0, 0.0, 1.0])
    p0, p1 = np.array([0.2, 0.0, 0.1]), np.array([-0.2, 0.0, 0.1])  # through the axis at s = 0.5
    s = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    d = np.array([1.0, 0.0, 0.0])
    out = pitch_directions(p0 + s[:, None] * (p1 - p0), origin, up, (p0, d), (p1, -d), s)
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(out[2], out[1], atol=1e-12)


def test_a_pitch_needs_a_base_joint_that_turns():
    joints = [Joint("lift", None, JointKind.PRISMATIC, (0, 0, 1), lower=0.0, upper=0.2),
              Joint("yaw", "lift", origin_xyz=(0, 0, 0.1), lower=-2.0, upper=2.0),
              Joint("pitch", "yaw", axis=(0, 1, 0), origin_xyz=(0.2, 0, 0), lower=-2.0, upper=2.0)]
    tree = JointTree(joints, [Effector("tip", "pitch", (0.1, 0, 0), axis=(1, 0, 0))])
    timeline = animation(tree, {"yaw": 0.1}, {"yaw": 0.5}, "tip").timeline
    with pytest.raises(ModelError, match="segment 0: turn: pitch needs tip's chain to start with a joint "
                                         "that turns; its first moving joint, 'lift', slides"):
        Animation("arm.yaml", timeline, paths=StraightPaths.of({0: LinePath("tip", Turn.PITCH)}))

