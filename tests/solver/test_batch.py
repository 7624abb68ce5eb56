"""solve_many: batch results agree with single solves, starts in every form, bad input refused."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose import BatchResult, load_arm, solve_many
from robopose.errors import ModelError, OptionError, UnknownNameError
from robopose.model import JointTree, Pose, forward, joint_frames
from robopose.model.transforms import matrix_rpy
from robopose.solver import Aim, CollisionAvoidance, SolveOptions, solve
from robopose.solver.target import target_at

from .conftest import figure, omx, random_q, skew

# every test here runs on the Python attempts and on the compiled ones (tests/solver/conftest.py)
pytestmark = pytest.mark.usefixtures("backend")

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "openmanipulator_x.yaml"


@pytest.fixture(scope="module")
def omx_config() -> JointTree:
    """The bundled OpenMANIPULATOR-X: its second finger mimics the first."""
    return load_arm(CONFIG).tree


def reached_targets(tree: JointTree, effectors: tuple[str, ...], count: int, seed: int):
    """Targets [m] of ``count`` random in-limit poses, (N, 3) per effector."""
    points = [forward(tree, random_q(tree, seed * 1000 + i)) for i in range(count)]
    return {e: np.array([p[e] for p in points]) for e in effectors}


def assert_agrees_with_single(tree: JointTree, result: BatchResult, start, targets, options) -> None:
    """Each problem: the same convergence as solve, errors within the tolerance, limits held,
    and the reported errors are those of the returned pose."""
    tol = options.tolerance_for(tree.reach)
    assert result.poses.shape == (len(result.converged), len(tree))
    assert np.all(result.poses >= tree.lower - 1e-12) and np.all(result.poses <= tree.upper + 1e-12)
    assert np.allclose(result.poses, tree.mimic_map.complete(result.poses))  # followers follow
    for i in range(len(result.converged)):
        one = {name: points[i] for name, points in targets.items()}
        single = solve(tree, start, one, options)
        assert bool(result.converged[i]) == single.converged, i
        at = forward(tree, result.poses[i])
        for k, name in enumerate(result.effectors):
            assert result.errors[i, k] == pytest.approx(np.linalg.norm(at[name] - one[name]), abs=1e-12)
            if single.converged:
                assert result.errors[i, k] <= tol


@pytest.mark.parametrize(
    ("build", "effectors"),
    [
        (omx, ("end_effector",)),
        (omx, ("end_effector", "gripper")),
        (figure, ("head", "l_hand", "r_hand")),  # a branching tree with a prismatic spine
        (skew, ("tip",)),  # tilted frames, oblique axes, a continuous joint
    ],
)
def test_batch_equals_single_solves(build, effectors) -> None:
    tree = build()
    targets = reached_targets(tree, effectors, 40, seed=len(effectors))
    options = SolveOptions()
    result = solve_many(tree, tree.zero_pose(), targets, options)
    assert result.converged.all()
    assert result.effectors == effectors and result.names == tree.names
    assert_agrees_with_single(tree, result, tree.zero_pose(), targets, options)


def test_the_bundled_branching_figure() -> None:
    tree = load_arm(CONFIG.parent / "planar_branching.yaml").tree
    effectors = ("head", "l_hand", "r_hand")
    targets = reached_targets(tree, effectors, 30, seed=9)
    options = SolveOptions(tolerance=1e-3 * tree.reach)
    start = tree.zero_pose()
    result = solve_many(tree, start, targets, options)
    assert result.converged.all()
    assert_agrees_with_single(tree, result, start, targets, options)


@pytest.mark.parametrize("effectors", [("end_effector",), ("end_effector", "gripper_sub")])
def test_mimic_gripper_of_the_bundled_arm(omx_config, effectors) -> None:
    # targeting the follower's fingertip moves the gripper leader through the mimic rule
    options = SolveOptions(tolerance=1e-3 * omx_config.reach)
    targets = reached_targets(omx_config, effectors, 40, seed=7)
    result = solve_many(omx_config, omx_config.zero_pose(), targets, options)
    assert result.converged.all()
    assert_agrees_with_single(omx_config, result, omx_config.zero_pose(), targets, options)
    g, sub = omx_config.index("gripper"), omx_config.index("gripper_sub")
    assert np.allclose(result.poses[:, sub], result.poses[:, g])


def test_one_problem_and_every_form_of_start(omx_config) -> None:
    targets = reached_targets(omx_config, ("end_effector",), 12, seed=3)
    home = omx_config.pose(joint2=-1.05, joint3=0.35, joint4=0.7)
    one = solve_many(omx_config, home, targets)
    as_rows = solve_many(omx_config, np.tile(home.q, (12, 1)), targets)
    as_vector = solve_many(omx_config, home.q, targets)
    as_poses = solve_many(omx_config, [home] * 12, targets)
    for other in (as_rows, as_vector, as_poses):
        assert np.array_equal(other.poses, one.poses)
        assert np.array_equal(other.converged, one.converged)
    first = solve_many(omx_config, home, {"end_effector": targets["end_effector"][:1]})
    assert first.poses.shape == (1, len(omx_config)) and first.errors.shape == (1, 1)
    assert first.converged[0] and first.pose(0)["joint1"] == first.poses[0, 0]
    none = solve_many(omx_config, home, {"end_effector": np.zeros((0, 3))})
    assert none.poses.shape == (0, len(omx_config)) and none.errors.shape == (0, 1)


def test_each_problem_starts_from_its_own_pose(omx_config) -> None:
    # starts on the targets' own poses: nothing to do, nothing moves
    rng = np.random.default_rng(5)
    starts = omx_config.clip(rng.uniform(omx_config.lower, omx_config.upper, (8, len(omx_config))))
    targets = {"end_effector": np.array([forward(omx_config, q)["end_effector"] for q in starts])}
    result = solve_many(omx_config, starts, targets)
    assert result.converged.all() and np.array_equal(result.poses, starts)
    assert np.all(result.iterations == 0)


def test_warm_starts_along_a_line_stay_close(omx_config) -> None:
    # samples of a line, each started from the joint-space blend of the end poses
    a, b = omx_config.pose(joint2=-0.6, joint3=0.3, joint4=0.6).q, omx_config.pose(
        joint1=0.5, joint2=-0.3, joint3=0.1, joint4=0.9).q
    s = np.linspace(0.0, 1.0, 50)[:, None]
    pa, pb = forward(omx_config, a)["end_effector"], forward(omx_config, b)["end_effector"]
    line = {"end_effector": pa + (pb - pa) * s}
    starts = a + (b - a) * s
    options = SolveOptions(tolerance=1e-4 * omx_config.reach)
    result = solve_many(omx_config, starts, line, options)
    assert result.converged.all()
    assert np.abs(np.diff(result.poses, axis=0)).max() < 0.1  # no branch flips between samples


def test_unreachable_targets_come_back_unconverged_and_closest(omx_config) -> None:
    options = SolveOptions(tolerance=1e-3 * omx_config.reach)
    far = np.array([[0.6, 0.1, 0.2], [-0.5, -0.5, 0.1], [0.0, 0.0, -0.4]])
    reachable = reached_targets(omx_config, ("end_effector",), 3, seed=11)["end_effector"]
    targets = {"end_effector": np.vstack([far, reachable])}
    result = solve_many(omx_config, omx_config.zero_pose(), targets, options)
    assert result.converged.tolist() == [False] * 3 + [True] * 3
    for i, point in enumerate(far):
        single = solve(omx_config, omx_config.zero_pose(), {"end_effector": point}, options)
        assert result.errors[i, 0] == pytest.approx(single.errors["end_effector"], rel=1e-3)
    assert np.all(result.poses >= omx_config.lower) and np.all(result.poses <= omx_config.upper)


def test_restarts_never_move_a_joint_no_target_depends_on() -> None:
    """As solve: the gripper, which no target asks for, keeps each problem's start, though some
    of these tip targets are reached only by restarts (14, 45 and 50 among them), and out of
    reach within the chain's length the other arm and the head keep theirs."""
    tree = omx()
    goals = np.array([forward(tree, random_q(tree, s))["end_effector"] for s in range(60)])
    starts = np.tile(tree.pose(gripper=0.012).q, (len(goals), 1))
    starts[::2, 4] = -0.004
    result = solve_many(tree, starts, {"end_effector": goals})
    assert result.converged.all()
    np.testing.assert_array_equal(result.poses[:, 4], starts[:, 4])
    tree = figure()
    starts = np.array([tree.clip(np.linspace(a, -a, len(tree))) for a in (-0.4, 0.3)])
    result = solve_many(tree, starts, {"l_hand": np.array([[0.1, 0.3, 0.2], [0.1, 0.2, -0.2]])})
    assert not result.converged.any()
    carrying = ("waist", "spine", "l_shoulder", "l_elbow", "l_wrist")
    idle = [j for j, name in enumerate(tree.names) if name not in carrying]
    np.testing.assert_array_equal(result.poses[:, idle], starts[:, idle])


def test_weights_are_used(omx_config) -> None:
    # two targets that cannot both be reached: the heavier one wins
    targets = {"end_effector": np.array([[0.2, 0.0, 0.1]]), "gripper": np.array([[0.0, 0.2, 0.3]])}
    heavy = solve_many(omx_config, omx_config.zero_pose(), targets, weights={"end_effector": 100.0})
    light = solve_many(omx_config, omx_config.zero_pose(), targets, weights={"gripper": 100.0})
    assert heavy.errors[0, 0] < light.errors[0, 0] and heavy.errors[0, 1] > light.errors[0, 1]


def test_bad_input_is_refused_with_the_effector_and_the_shape(omx_config) -> None:
    zero = omx_config.zero_pose()
    with pytest.raises(ModelError, match=r"targets\['end_effector'\] must be an \(N, 3\).*shape \(4, 2\)"):
        solve_many(omx_config, zero, {"end_effector": np.zeros((4, 2))})
    with pytest.raises(ModelError, match=r"shape \(3,\)"):
        solve_many(omx_config, zero, {"end_effector": [0.2, 0.0, 0.1]})
    with pytest.raises(ModelError, match=r"targets\['gripper'\] has 2 points, targets\['end_effector'\] has"):
        solve_many(omx_config, zero, {"end_effector": np.zeros((3, 3)), "gripper": np.zeros((2, 3))})
    with pytest.raises(ModelError, match=r"targets\['end_effector'\]\[1\] must be finite"):
        solve_many(omx_config, zero, {"end_effector": [[0.1, 0, 0], [math.nan, 0, 0]]})
    with pytest.raises(UnknownNameError, match="hand"):
        solve_many(omx_config, zero, {"hand": np.zeros((1, 3))})
    with pytest.raises(ModelError, match=r"start must be one pose \(6,\) or 3 poses \(3, 6\).*\(2, 6\)"):
        solve_many(omx_config, np.zeros((2, 6)), {"end_effector": np.zeros((3, 3))})
    with pytest.raises(ModelError, match="start has 2 poses for 3 problems"):
        solve_many(omx_config, [zero, zero], {"end_effector": np.zeros((3, 3))})
    with pytest.raises(ModelError, match="at least one target"):
        solve_many(omx_config, zero, {})
    with pytest.raises(OptionError, match="fallback"):
        solve_many(omx_config, zero, {"end_effector": np.zeros((1, 3))}, fallback=-1)


def test_collision_avoidance_is_refused(omx_config) -> None:
    from robopose.collision import CollisionChecker

    arm = load_arm(CONFIG)
    avoid = CollisionAvoidance(CollisionChecker(arm.tree, arm.collision), margin=0.005)
    with pytest.raises(OptionError, match="avoid_collisions"):
        solve_many(arm.tree, arm.tree.zero_pose(), {"end_effector": np.zeros((1, 3))},
                   SolveOptions(avoid_collisions=avoid))


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), count=st.integers(1, 30))
def test_targets_from_real_poses_are_reached(omx_config, seed, count) -> None:
    # the fingertips too fix the whole pose, which rare targets make hard for solve as well
    # (restarts find it or not): the property is asked of the end effector alone
    rng = np.random.default_rng(seed)
    poses = omx_config.clip(rng.uniform(omx_config.lower, omx_config.upper, (count, len(omx_config))))
    targets = {"end_effector": np.array([forward(omx_config, q)["end_effector"] for q in poses])}
    options = SolveOptions(tolerance=1e-4 * omx_config.reach)
    result = solve_many(omx_config, omx_config.zero_pose(), targets, options)
    assert result.converged.all()
    assert np.all(result.errors <= 1e-4 * omx_config.reach)
    assert np.all(result.poses >= omx_config.lower) and np.all(result.poses <= omx_config.upper)


def _with_axis(tree: JointTree, effector: str, axis) -> JointTree:
    effectors = [replace(e, axis=axis) if e.name == effector else e for e in tree.effectors]
    return JointTree(tree.joints, effectors)


def _aimed(tree: JointTree, effector: str, aim: Aim, count: int, seed: int):
    """Targets of random in-limit poses: positions (N, 3) and directions (N, 3) or rotations (N, 3, 3)."""
    rng = np.random.default_rng(seed)
    made = [target_at(tree, Pose(tree.names, tree.complete(rng.uniform(tree.lower, tree.upper)), tree=tree),
                      effector, aim) for _ in range(count)]
    positions = np.array([t.position for t in made])
    if aim is Aim.DIRECTION:
        return made, positions, np.array([t.direction for t in made])
    return made, positions, np.array([np.reshape(t.rotation, (3, 3)) for t in made])


def test_directions_are_reached_as_single_solves_reach_them(omx_config) -> None:
    tree = _with_axis(omx_config, "end_effector", (1.0, 0.0, 0.0))  # the gripper's approach axis
    made, positions, directions = _aimed(tree, "end_effector", Aim.DIRECTION, 30, seed=21)
    options = SolveOptions(tolerance=1e-3 * tree.reach)
    result = solve_many(tree, tree.zero_pose(), {"end_effector": positions}, options,
                        directions={"end_effector": directions})
    assert result.converged.all()
    for i, target in enumerate(made):
        single = solve(tree, tree.zero_pose(), {"end_effector": target}, options)
        assert single.converged
        reached = target_at(tree, result.pose(i), "end_effector", Aim.DIRECTION)
        angle = math.acos(min(1.0, float(np.dot(reached.direction, target.direction))))
        assert result.angle_errors[i, 0] == pytest.approx(angle, abs=1e-6)
        assert angle <= options.angle_tolerance
        assert np.linalg.norm(np.subtract(reached.position, target.position)) <= options.tolerance


@pytest.mark.parametrize("form", ["matrix", "quaternion", "rpy"])
def test_orientations_in_every_form(form) -> None:
    tree = load_arm(CONFIG.parent / "koch_v1_1.yaml").tree
    effector = tree.effector_names[0]
    made, positions, rotations = _aimed(tree, effector, Aim.ORIENTATION, 20, seed=4)
    given_as = {"matrix": rotations,
                "quaternion": np.array([t.quaternion for t in made]),
                "rpy": np.array([matrix_rpy(r) for r in rotations])}[form]
    options = SolveOptions(tolerance=1e-3 * tree.reach)
    result = solve_many(tree, tree.zero_pose(), {effector: positions}, options,
                        orientations={effector: given_as})
    singles = [solve(tree, tree.zero_pose(), {effector: t}, options) for t in made]
    assert result.converged.sum() >= sum(s.converged for s in singles) - 1
    for i in np.flatnonzero(result.converged):
        m = joint_frames(tree, result.poses[i])[tree.index(tree.effector(effector).joint)][:3, :3]
        m = m @ np.reshape(tree.effector(effector).rotation, (3, 3))
        angle = math.acos(min(1.0, max(-1.0, (np.trace(m.T @ rotations[i]) - 1.0) / 2.0)))
        assert angle <= options.angle_tolerance + 1e-9
        assert result.angle_errors[i, 0] == pytest.approx(angle, abs=1e-6)
    assert np.all(result.poses >= tree.lower - 1e-12) and np.all(result.poses <= tree.upper + 1e-12)


def test_bad_orientation_parts_are_refused(omx_config) -> None:
    zero = omx_config.zero_pose()
    points = {"end_effector": np.zeros((2, 3))}
    shaped = r"directions\['end_effector'\] must have shape \(2, 3\), got shape \(2, 4\)"
    with pytest.raises(ModelError, match=shaped):
        solve_many(omx_config, zero, points, directions={"end_effector": np.ones((2, 4))})
    with pytest.raises(ModelError, match=r"orientations\['end_effector'\] must have shape \(2, 3\) or"):
        solve_many(omx_config, zero, points, orientations={"end_effector": np.ones((2, 2))})
    with pytest.raises(ModelError, match=r"directions\['gripper'\]: the effector needs a position"):
        solve_many(omx_config, zero, points, directions={"gripper": np.ones((2, 3))})
    with pytest.raises(ModelError, match=r"directions\['end_effector'\]\[1\] must not be zero"):
        solve_many(omx_config, zero, points, directions={"end_effector": [[0, 0, 1], [0, 0, 0]]})


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), count=st.integers(1, 12))
def test_directions_from_real_poses_are_reached(omx_config, seed, count) -> None:
    tree = _with_axis(omx_config, "end_effector", (1.0, 0.0, 0.0))
    made, positions, directions = _aimed(tree, "end_effector", Aim.DIRECTION, count, seed)
    options = SolveOptions(tolerance=1e-3 * tree.reach)
    result = solve_many(tree, tree.zero_pose(), {"end_effector": positions}, options,
                        directions={"end_effector": directions})
    assert result.converged.all()
    for i, target in enumerate(made):  # checked with the model's kinematics, not the solver's word
        reached = target_at(tree, result.pose(i), "end_effector", Aim.DIRECTION)
        assert float(np.dot(reached.direction, target.direction)) >= math.cos(options.angle_tolerance) - 1e-12
        assert np.linalg.norm(np.subtract(reached.position, target.position)) <= options.tolerance
    assert np.all(result.poses >= tree.lower - 1e-12) and np.all(result.poses <= tree.upper + 1e-12)
