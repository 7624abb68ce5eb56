"""Direction and orientation targets: reached from real poses, compromised when out of reach."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from robopose import load_arm
from robopose.errors import ModelError
from robopose.model import JointTree, Pose
from robopose.solver import Aim, Part, SolveOptions, Target, solve, step
from robopose.solver.ccd import sweep_root_first, sweep_tip_first
from robopose.solver.kernel import kernel_for
from robopose.solver.problem import Problem
from robopose.solver.target import matrix_quaternion, quaternion_matrix, target_at

# every test here runs on the Python attempts and on the compiled ones (tests/solver/conftest.py)
pytestmark = pytest.mark.usefixtures("backend")

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _with_axis(tree: JointTree, effector: str, axis) -> JointTree:
    effectors = [replace(e, axis=axis) if e.name == effector else e for e in tree.effectors]
    return JointTree(tree.joints, effectors)


@pytest.fixture(scope="module")
def omx() -> JointTree:
    """The bundled OpenMANIPULATOR-X (mimic gripper) with the gripper's approach axis along x."""
    return _with_axis(load_arm(CONFIGS / "openmanipulator_x.yaml").tree, "end_effector", (1.0, 0.0, 0.0))


@pytest.fixture(scope="module")
def koch() -> JointTree:
    return load_arm(CONFIGS / "koch_v1_1.yaml").tree


def _random_pose(tree: JointTree, seed: int) -> Pose:
    rng = np.random.default_rng(seed)
    return Pose(tree.names, tree.complete(rng.uniform(tree.lower, tree.upper)), tree=tree)


def _zero(tree: JointTree) -> Pose:
    return Pose(tree.names, tree.complete(np.clip(np.zeros(len(tree)), tree.lower, tree.upper)), tree=tree)


def _check_reached(tree: JointTree, result, effector: str, target: Target, aim: Aim) -> None:
    tol = 1e-3 * tree.reach
    assert result.converged, (result.errors, result.angle_errors, result.missed)
    assert result.missed == ()
    q = result.pose.q
    assert np.all(q >= tree.lower - 1e-12) and np.all(q <= tree.upper + 1e-12)
    # checked with the model's own forward kinematics, not the solver's word
    reached = target_at(tree, result.pose, effector, aim)
    assert np.linalg.norm(np.subtract(reached.position, target.position)) <= tol
    if aim is Aim.DIRECTION:
        assert target.direction is not None and reached.direction is not None
        angle = math.acos(min(1.0, float(np.dot(reached.direction, target.direction))))
    else:
        assert target.rotation is not None and reached.rotation is not None
        a, b = np.reshape(target.rotation, (3, 3)), np.reshape(reached.rotation, (3, 3))
        angle = math.acos(min(1.0, max(-1.0, (np.trace(a.T @ b) - 1.0) / 2.0)))
    assert angle <= 1e-3 + 1e-9
    assert result.angle_errors[effector] == pytest.approx(angle, abs=1e-6)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_a_position_and_direction_from_a_real_pose_is_reached(omx, seed):
    target = target_at(omx, _random_pose(omx, seed), "end_effector", Aim.DIRECTION)
    result = solve(omx, _zero(omx), {"end_effector": target}, SolveOptions(tolerance=1e-3 * omx.reach))
    _check_reached(omx, result, "end_effector", target, Aim.DIRECTION)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_a_position_and_orientation_from_a_real_pose_is_reached(koch, seed):
    target = target_at(koch, _random_pose(koch, seed), "wrist", Aim.ORIENTATION)
    result = solve(koch, _zero(koch), {"wrist": target}, SolveOptions(tolerance=1e-3 * koch.reach))
    _check_reached(koch, result, "wrist", target, Aim.ORIENTATION)


def _weighted_cost(tree: JointTree, q: list[float], targets, weights=None) -> float:
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, targets, weights)
    rots, pos, _ = kernel.frames(q)
    return problem.cost(problem.positions(kernel, rots, pos))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), tip_first=st.booleans(), ow=st.floats(0.0, 10.0),
       full=st.booleans())
def test_a_sweep_never_raises_the_weighted_error_with_orientation_terms(omx, koch, seed, tip_first, ow, full):
    tree, effector = (koch, "wrist") if full else (omx, "end_effector")
    aim = Aim.ORIENTATION if full else Aim.DIRECTION
    goal = target_at(tree, _random_pose(tree, seed), effector, aim, orientation_weight=ow)
    targets: dict[str, object] = {effector: goal, "gripper": goal.position}
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, targets, {"gripper": 0.3})
    q = tree.complete(_random_pose(tree, seed + 1).q).tolist()
    before = _weighted_cost(tree, q, targets, {"gripper": 0.3})
    for _ in range(3):
        (sweep_tip_first if tip_first else sweep_root_first)(kernel, problem, q)
        after = _weighted_cost(tree, q, targets, {"gripper": 0.3})
        assert after <= before * (1 + 1e-12) + 1e-15
        before = after
    assert all(lo - 1e-12 <= v <= hi + 1e-12 for v, lo, hi in zip(q, tree.lower, tree.upper))


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_step_never_raises_the_error_and_stays_in_limits(omx, seed):
    goal = target_at(omx, _random_pose(omx, seed), "end_effector", Aim.DIRECTION)
    start = _random_pose(omx, seed + 7)
    first = step(omx, start, {"end_effector": goal})
    second = step(omx, first.pose, {"end_effector": goal})
    assert second.total_error <= first.total_error * (1 + 1e-12) + 1e-15
    q = second.pose.q
    assert np.all(q >= omx.lower) and np.all(q <= omx.upper)
    assert set(second.angle_errors) == {"end_effector"}


def test_a_whole_orientation_the_four_joints_cannot_reach_is_the_best_compromise_and_says_so(omx):
    pose = _random_pose(omx, 3)
    exact = target_at(omx, pose, "end_effector", Aim.ORIENTATION)
    assert exact.rotation is not None
    roll = np.array([[1, 0, 0], [0, math.cos(0.5), -math.sin(0.5)], [0, math.sin(0.5), math.cos(0.5)]])
    rolled = np.reshape(exact.rotation, (3, 3)) @ roll  # about the approach axis: no joint does that
    options = SolveOptions(tolerance=1e-3 * omx.reach)
    target = Target(exact.position, quaternion=matrix_quaternion(rolled), orientation_weight=1e-3)
    result = solve(omx, _zero(omx), {"end_effector": target}, options)
    assert not result.converged
    assert ("end_effector", Part.ORIENTATION) in result.missed
    # the direction part of the frame is still reachable: the compromise keeps the roll alone
    assert result.angle_errors["end_effector"] == pytest.approx(0.5, abs=0.02)
    # weighted towards the position, the point is met; weighted towards the frame, it is not
    assert result.errors["end_effector"] <= 1e-3 * omx.reach
    heavy = solve(omx, _zero(omx), {"end_effector": replace(target, orientation_weight=1e3)}, options)
    assert heavy.angle_errors["end_effector"] < result.angle_errors["end_effector"]
    assert heavy.total_error > result.total_error


def test_rpy_and_quaternion_ask_for_the_same_orientation(koch):
    target = target_at(koch, _random_pose(koch, 11), "wrist", Aim.ORIENTATION)
    assert target.quaternion is not None and target.rotation is not None
    from_rpy = Target(target.position, rpy=_rpy(target.rotation))
    assert from_rpy.rotation == pytest.approx(target.rotation, abs=1e-12)
    assert quaternion_matrix(matrix_quaternion(np.reshape(target.rotation, (3, 3)))) == pytest.approx(
        target.rotation, abs=1e-12)
    a = solve(koch, _zero(koch), {"wrist": target})
    b = solve(koch, _zero(koch), {"wrist": from_rpy})
    assert a.converged and b.converged
    np.testing.assert_allclose(a.pose.q, b.pose.q, atol=1e-6)


def _rpy(rotation) -> tuple[float, float, float]:
    from robopose.model.transforms import matrix_rpy

    return matrix_rpy(np.reshape(rotation, (3, 3)))


def test_plain_points_and_targets_mix_and_plain_results_have_no_angles(omx):
    goal = target_at(omx, _random_pose(omx, 5), "end_effector", Aim.POINT)
    plain = solve(omx, _zero(omx), {"end_effector": list(goal.position)})
    wrapped = solve(omx, _zero(omx), {"end_effector": goal})
    assert plain.angle_errors == {} and wrapped.angle_errors == {}
    np.testing.assert_allclose(plain.pose.q, wrapped.pose.q)


def test_an_orientation_only_target_on_a_slide_takes_no_part_of_the_slide():
    from robopose.model import Effector, Joint, JointKind

    joints = [Joint("turn", None, lower=-3.0, upper=3.0),
              Joint("slide", "turn", JointKind.PRISMATIC, axis=(1, 0, 0), lower=0.0, upper=0.1)]
    tree = JointTree(joints, [Effector("tool", "slide", (0.1, 0, 0), axis=(1, 0, 0))])
    start = Pose(tree.names, [0.0, 0.05], tree=tree)
    result = solve(tree, start, {"tool": Target((0.0, 0.0, 0.0), direction=(0, 1, 0), weight=0.0)})
    assert result.converged
    assert result.pose["turn"] == pytest.approx(math.pi / 2, abs=1e-3)
    assert result.pose["slide"] == pytest.approx(0.05)


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"direction": (0, 0, 0)}, "zero"),
    ({"direction": (0, 0, 1), "rpy": (0, 0, 0)}, "one of"),
    ({"quaternion": (0, 0, 1)}, "4 finite"),
    ({"rpy": (0, math.nan, 0)}, "rpy"),
    ({"orientation_weight": -1.0}, "orientation_weight"),
])
def test_bad_targets_say_what_is_wrong(kwargs, words):
    with pytest.raises(ModelError, match=words):
        Target((0.1, 0.0, 0.1), **kwargs)


@pytest.fixture(scope="module")
def omx_avoid(omx):
    from robopose.collision import CollisionChecker
    from robopose.solver import CollisionAvoidance

    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    return CollisionAvoidance(CollisionChecker(omx, arm.collision))


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_direction_targets_are_solved_clear_of_collisions_with_the_mimic_gripper(omx, omx_avoid, seed):
    pose = _random_pose(omx, seed)
    assume(omx_avoid.clear(pose.q))
    target = target_at(omx, pose, "end_effector", Aim.DIRECTION)
    options = SolveOptions(tolerance=1e-3 * omx.reach, avoid_collisions=omx_avoid)
    result = solve(omx, _zero(omx), {"end_effector": target}, options)
    assert result.clearance is not None
    if result.converged:
        assert result.clearance > omx_avoid.margin and omx_avoid.clear(result.pose.q)
        _check_reached(omx, result, "end_effector", target, Aim.DIRECTION)
    else:  # only when the clearance could not be kept: the parts are met or named
        assert result.clearance <= omx_avoid.margin or result.missed
    # the mimic follower follows its leader in the result
    np.testing.assert_allclose(omx.complete(np.array(result.pose.q)), result.pose.q)
