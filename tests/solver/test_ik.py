"""The public solver API: solve and step on serial, branching and prismatic arms."""

import math
import random

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import robopose
from robopose.errors import ModelError, OptionError, UnknownNameError
from robopose.model import Effector, Joint, JointKind, JointTree, Pose, forward
from robopose.solver import IKResult, Ordering, SolveOptions, solve, step
from robopose.solver.attempts import half_turn, near
from robopose.solver.kernel import REVOLUTE, kernel_for
from robopose.solver.problem import Problem

# every test here runs on the Python attempts and on the compiled ones (tests/solver/conftest.py)
pytestmark = pytest.mark.usefixtures("backend")

# Reachable by construction; the benchmark shows no misses in thousands of such targets, so a
# miss here is a regression, not bad luck.
REACHABLE = {
    "planar3": ("tip",),
    "omx": ("end_effector",),
    "figure": ("head", "l_hand", "r_hand"),
    "scara": ("tool",),
    "skew": ("tip",),
}


def errors_by_fk(tree, pose, targets):
    points = forward(tree, pose)
    return {n: float(np.linalg.norm(points[n] - np.asarray(t))) for n, t in targets.items()}


def within(tree, pose):
    return bool(np.all(pose.q >= tree.lower) and np.all(pose.q <= tree.upper))


def test_top_level_exports_are_the_solver():
    assert robopose.solve is solve and robopose.step is step
    assert robopose.IKResult is IKResult and robopose.Ordering is Ordering


@pytest.mark.parametrize("name", sorted(REACHABLE))
@given(seed=st.integers(0, 2**31 - 1))
def test_targets_from_random_in_limit_poses_are_reached(arms, draw, name, seed):
    tree = arms[name]
    goal = forward(tree, draw(tree, seed))
    targets = {n: goal[n] for n in REACHABLE[name]}
    result = solve(tree, tree.zero_pose(), targets)
    tol = 1e-5 * tree.reach
    assert result.converged
    assert within(tree, result.pose)
    fk = errors_by_fk(tree, result.pose, targets)
    assert max(fk.values()) <= tol
    for n in targets:
        assert result.errors[n] == pytest.approx(fk[n], abs=1e-12)


@pytest.mark.parametrize("name", sorted(REACHABLE))
@given(seed=st.integers(0, 2**31 - 1), scale=st.floats(0.0, 3.0), offset=st.floats(-2.0, 2.0))
def test_results_are_always_within_limits(arms, draw, name, seed, scale, offset):
    """Any targets, reachable or not, and a start outside the limits."""
    tree = arms[name]
    goal = forward(tree, draw(tree, seed))
    targets = {n: goal[n] * scale for n in REACHABLE[name]}
    start = Pose(tree.names, draw(tree, seed + 1) + offset)
    result = solve(tree, start, targets, SolveOptions(restarts=3))
    assert within(tree, result.pose)
    assert result.total_error == pytest.approx(sum(e * e for e in result.errors.values()), abs=1e-12)


def test_unreachable_target_is_a_normal_result(arms):
    tree = arms["planar3"]  # links 0.3 + 0.25 + 0.15 = 0.7 m
    result = solve(tree, tree.zero_pose(), {"tip": (0.0, 1.0, 0.0)})
    assert not result.converged
    assert result.errors["tip"] == pytest.approx(0.3, abs=1e-6)
    tip = forward(tree, result.pose)["tip"]
    np.testing.assert_allclose(tip, (0.0, 0.7, 0.0), atol=1e-5)


def test_unknown_effector_raises_and_lists_the_known(arms):
    tree = arms["omx"]
    with pytest.raises(UnknownNameError) as caught:
        solve(tree, tree.zero_pose(), {"hand": (0.2, 0, 0.1)})
    assert caught.value.known == ("end_effector", "gripper")
    assert "'hand'" in str(caught.value) and "end_effector, gripper" in str(caught.value)


def test_a_pose_of_another_tree_raises(arms):
    with pytest.raises(ModelError, match="missing joints"):
        solve(arms["omx"], arms["planar3"].zero_pose(), {"end_effector": (0.2, 0, 0.1)})
    with pytest.raises(ModelError, match="3 values"):
        step(arms["omx"], np.zeros(3), {"end_effector": (0.2, 0, 0.1)})


def two_link_with_elbow_effector() -> JointTree:
    joints = [Joint("a", None, lower=-3, upper=3), Joint("b", "a", origin_xyz=(0.5, 0, 0), lower=-3, upper=3)]
    return JointTree(joints, [Effector("elbow", "b"), Effector("tip", "b", (0.5, 0, 0))])


@pytest.mark.parametrize("heavy", ["elbow", "tip"])
def test_weights_decide_between_conflicting_targets(heavy):
    tree = two_link_with_elbow_effector()
    # each alone is reachable; together they are not (the tip is 0.92 m from the elbow target)
    targets = {"elbow": (0.0, 0.5, 0.0), "tip": (0.9, 0.3, 0.0)}
    light = "tip" if heavy == "elbow" else "elbow"
    result = solve(tree, tree.zero_pose(), targets, weights={heavy: 20.0, light: 1.0})
    assert not result.converged
    assert result.errors[heavy] < 0.25 * result.errors[light]


def test_step_is_one_sweep_and_solve_repeats_it(arms):
    tree = arms["planar3"]
    targets = {"tip": (0.2, 0.4, 0.0)}
    one = step(tree, tree.zero_pose(), targets, SolveOptions(ordering=Ordering.TIP_FIRST))
    assert one.iterations == 1
    plain = solve(tree, tree.zero_pose(), targets, SolveOptions(
        ordering=Ordering.TIP_FIRST, polish=False, restarts=0, iterations_per_attempt=1))
    assert plain.pose == one.pose
    pose, errors = tree.zero_pose(), []
    for _ in range(5):
        pose = step(tree, pose, targets).pose
        errors.append(errors_by_fk(tree, pose, targets)["tip"])
    assert errors == sorted(errors, reverse=True)


@pytest.mark.parametrize("ordering", list(Ordering))
def test_every_ordering_solves_a_branching_tree_with_three_targets(arms, draw, ordering):
    tree = arms["figure"]
    for seed in range(10):
        goal = forward(tree, draw(tree, 100 + seed))
        result = solve(tree, tree.zero_pose(), goal, SolveOptions(ordering=ordering))
        assert result.converged, (seed, result.errors)


@pytest.mark.parametrize("ordering", [Ordering.TIP_FIRST, Ordering.ROOT_FIRST])
def test_plain_ccd_converges_on_an_easy_target(arms, ordering):
    tree = arms["planar3"]
    targets = {"tip": (0.35, 0.3, 0.0)}
    result = solve(tree, tree.zero_pose(), targets, SolveOptions(
        ordering=ordering, polish=False, restarts=0, iterations_per_attempt=2000, tolerance=1e-6))
    assert result.converged and result.restarts == 0


def test_prismatic_lift_reaches_heights(arms):
    tree = arms["scara"]
    for height in (0.35 - 0.03, 0.25, 0.35 - 0.23):
        result = solve(tree, tree.zero_pose(), {"tool": (0.3, 0.2, height)})
        assert result.converged
        assert result.pose["lift"] == pytest.approx(0.35 - 0.03 - height, abs=1e-6)


def test_warm_start_follows_a_drag_with_small_moves(arms, draw):
    tree = arms["omx"]
    q = draw(tree, 11)
    pose = solve(tree, tree.zero_pose(), {"end_effector": forward(tree, q)["end_effector"]}).pose
    for k in range(1, 20):
        goal = forward(tree, q + 0.01 * k)["end_effector"]
        result = solve(tree, pose, {"end_effector": goal})
        assert result.converged and result.restarts == 0
        assert result.iterations <= 4
        assert np.max(np.abs(result.pose.q - pose.q)) < 0.1  # continuous, no jump to another branch
        pose = result.pose


def test_a_start_already_on_target_costs_nothing(arms, draw):
    tree = arms["skew"]
    pose = Pose(tree.names, draw(tree, 4))
    result = solve(tree, pose, {"tip": forward(tree, pose)["tip"]})
    assert result.converged and result.iterations == 0 and result.pose == pose


def test_solve_is_deterministic(arms):
    tree = arms["figure"]
    targets = {"l_hand": (-0.5, 0.2, 0.0), "r_hand": (0.1, 0.9, 0.0)}
    assert solve(tree, tree.zero_pose(), targets) == solve(tree, tree.zero_pose(), targets)


def test_continuous_joint_takes_the_short_way(arms):
    tree = arms["skew"]
    start = tree.zero_pose().replace(a=10 * math.pi)
    goal = forward(tree, start.replace(a=10 * math.pi + 0.3))["tip"]
    result = solve(tree, start, {"tip": goal})
    assert result.converged
    assert abs(result.pose["a"] - start["a"]) < math.pi


@pytest.mark.parametrize(("bad", "message"), [
    ({"iterations_per_attempt": 0}, "iterations_per_attempt must be an integer ≥ 1, got 0"),
    ({"restarts": -1}, "restarts must be an integer ≥ 0, got -1"),
    ({"ccd_sweeps": 1.5}, "ccd_sweeps must be an integer ≥ 0, got 1.5"),
    ({"tolerance": float("nan")}, "tolerance must be a finite number ≥ 0 [m] or None, got nan"),
    ({"warm_start_radius": -0.1}, "warm_start_radius must be a finite number ≥ 0, got -0.1"),
    ({"ordering": "tip-first"}, "ordering must be an Ordering, got 'tip-first'"),
    ({"seed": True}, "seed must be an integer, got True"),
])
def test_bad_options_are_rejected(bad, message):
    with pytest.raises(OptionError) as caught:
        SolveOptions(**bad)
    assert str(caught.value) == message
    assert caught.value.option == next(iter(bad))


def test_options_are_one_frozen_value_with_the_old_defaults():
    options = SolveOptions()
    assert (options.tolerance, options.ordering, options.iterations_per_attempt, options.ccd_sweeps,
            options.polish, options.polish_steps, options.restarts, options.seed) == (
        None, Ordering.ALTERNATE, 100, 2, True, 30, 30, 0)
    assert options.tolerance_for(2.0) == pytest.approx(2e-5)
    with pytest.raises(AttributeError):
        options.restarts = 3  # type: ignore[misc]
    assert robopose.SolveOptions is SolveOptions


def test_an_effector_nothing_can_move_is_reported_not_raised():
    post = Joint("post", None, JointKind.FIXED, origin_xyz=(0, 0, 0.2))
    tree = JointTree([post], [Effector("top", "post")])
    result = solve(tree, tree.zero_pose(), {"top": (0.0, 0.0, 0.5)})
    assert not result.converged
    assert result.errors["top"] == pytest.approx(0.3)


def test_alternate_ordering_rescues_a_straight_arm_saddle(arms):
    """From the straight zero pose root-first CCD aims the SCARA arm at the target and stalls
    on a saddle; the default tries tip-first from the same start before any random restart."""
    tree = arms["scara"]
    targets = {"tool": (0.2, 0.25, 0.2)}
    stuck = solve(tree, tree.zero_pose(), targets, SolveOptions(ordering=Ordering.ROOT_FIRST, restarts=0))
    assert not stuck.converged
    rescued = solve(tree, tree.zero_pose(), targets)
    assert rescued.converged and rescued.restarts == 1


def _omx_with_yaw_upper(tree, upper):
    yaw = tree.joints[0]
    joints = [Joint(yaw.name, None, origin_xyz=yaw.origin_xyz, lower=yaw.lower, upper=upper)]
    joints += tree.joints[1:]
    return JointTree(joints, list(tree.effectors))


@pytest.mark.parametrize("yaw_upper", [math.pi, 3.14005867])  # the config's servo-clipped bound
def test_both_omx_effectors_are_reached_from_zero(arms, yaw_upper):
    """Both OpenMANIPULATOR-X effectors fix the yaw's half turn by the gripper's sideways offset;
    the arm facing the targets but on the wrong side is a strong local minimum that random
    restarts followed by CCD rarely leave. Before the half-turn restarts, 5 of these failed."""
    tree = _omx_with_yaw_upper(arms["omx"], yaw_upper)
    rng = np.random.default_rng(2024)
    missed = []
    for i in range(300):
        goal = forward(tree, rng.uniform(tree.lower, tree.upper))
        targets = {n: goal[n] for n in ("end_effector", "gripper")}
        result = solve(tree, tree.zero_pose(), targets, SolveOptions(tolerance=1e-6 * tree.reach))
        assert within(tree, result.pose)
        if not result.converged:
            missed.append(i)
    assert missed == []


def test_restart_seeds_stay_inside_the_limits(arms):
    """Half-turned and perturbed restart poses are in the limits, also for continuous joints."""
    for name, tree in arms.items():
        kernel = kernel_for(tree)
        rng = random.Random(7)
        lo, hi = np.maximum(tree.lower, -10.0), np.minimum(tree.upper, 10.0)
        for _ in range(50):
            best = [rng.uniform(a, b) for a, b in zip(lo, hi)]
            assert within(tree, Pose(tree.names, near(kernel, best, rng))), name
            for j in range(len(tree)):
                if kernel.kind[j] == REVOLUTE:
                    turned = half_turn(kernel, j, best[j])
                    assert tree.lower[j] <= turned <= tree.upper[j], name
                    if tree.upper[j] - tree.lower[j] >= 2 * math.pi:
                        assert math.cos(turned - best[j]) == pytest.approx(-1.0)


@pytest.mark.parametrize(("name", "targeted", "far"), [
    ("omx", "end_effector", (0.0, 0.0, -0.25)),  # under the base: the limits keep it out
    ("figure", "head", (0.1, 0.3, 0.2)),  # off the figure's plane, within its reach
    ("figure", "l_hand", (0.1, 0.3, 0.2)),
])
def test_restarts_never_move_a_joint_no_target_depends_on(arms, name, targeted, far):
    """Out of reach within the chain's length, so every kind of restart runs: the joints that
    cannot move the target (the gripper, the other arm, the head) stay where the start has them."""
    tree = arms[name]
    start = tree.clip(np.linspace(-0.4, 0.4, len(tree)))
    pose = tree.zero_pose().with_q(start)
    result = solve(tree, pose, {targeted: far})
    assert result.restarts > 3 and not result.converged
    kernel = kernel_for(tree)
    carried = set(Problem(tree, kernel, {targeted: far}).active)
    for j, name_ in enumerate(tree.names):
        if j not in carried:
            assert result.pose[name_] == pytest.approx(start[j], abs=0.0), name_


@pytest.mark.parametrize("seed", [14, 236, 323])
def test_a_target_reached_by_a_restart_keeps_the_gripper_as_it_was(arms, draw, seed):
    """Targets of the arm's tip that the first attempts miss (a random restart reaches them):
    the gripper, which no target asks for, keeps the start's opening."""
    tree = arms["omx"]
    start = tree.pose(gripper=0.012)
    result = solve(tree, start, {"end_effector": forward(tree, draw(tree, seed))["end_effector"]})
    assert result.converged and result.restarts > 0
    assert result.pose["gripper"] == 0.012


@pytest.mark.parametrize("name", sorted(REACHABLE))
def test_the_result_pose_is_an_ordinary_pose(arms, draw, name):
    tree = arms[name]
    goal = forward(tree, draw(tree, 7))
    result = solve(tree, tree.zero_pose(), {n: goal[n] for n in REACHABLE[name]})
    pose = result.pose
    same = Pose(tree.names, pose.q, tree=tree)
    assert pose == same and hash(pose) == hash(same)
    assert not pose.q.flags.writeable and pose.q.dtype == float
    assert [pose[n] for n in tree.names] == pose.q.tolist()
    assert pose.replace({tree.names[0]: 0.0})[tree.names[0]] == 0.0
    with pytest.raises(UnknownNameError):
        pose["nope"]
