"""The solver with mimic joints: only independent joints are chosen, followers always follow."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.model import JointTree, Pose, forward
from robopose.solver import Ordering, SolveOptions, solve, step
from robopose.solver.ccd import sweep_root_first, sweep_tip_first
from robopose.solver.coupled import coupled_update
from robopose.solver.kernel import kernel_for
from robopose.solver.problem import Problem
from tests.model.mimic_arms import MIMIC_ARMS, geared, gripper_arm

# every test here runs on the Python attempts and on the compiled ones (tests/solver/conftest.py)
pytestmark = pytest.mark.usefixtures("backend")

CASES = sorted(MIMIC_ARMS)


def random_reachable(tree: JointTree, rng: np.random.Generator) -> np.ndarray:
    """A random in-limit, complete configuration."""
    lo, hi = np.maximum(tree.lower, -math.pi), np.minimum(tree.upper, math.pi)
    return tree.complete(rng.uniform(lo, hi))


def consistent(tree: JointTree, pose: Pose) -> bool:
    return bool(np.array_equal(tree.complete(pose.q), pose.q))


def weighted_error(tree: JointTree, q, targets) -> float:
    points = forward(tree, q)
    return sum(float(np.sum((points[n] - t) ** 2)) for n, t in targets.items())


@pytest.mark.parametrize("case", CASES)
def test_targets_reached_only_through_mimic_joints_converge(case):
    build, effectors = MIMIC_ARMS[case]
    tree = build()
    rng = np.random.default_rng(7)
    for _ in range(60):
        points = forward(tree, random_reachable(tree, rng))
        targets = {e: points[e] for e in effectors}
        result = solve(tree, tree.zero_pose(), targets, SolveOptions(tolerance=1e-7))
        assert result.converged, (case, targets, result)
        assert consistent(tree, result.pose)
        assert tree.within_limits(result.pose, tol=0.0)
        check = forward(tree, result.pose)
        assert all(np.linalg.norm(check[e] - targets[e]) <= 1e-7 for e in effectors)


def test_a_target_on_the_follower_moves_the_leader():
    tree = gripper_arm()
    target = forward(tree, tree.pose(pitch=0.3, left=0.02))["right_tip"]
    result = solve(tree, tree.zero_pose(), {"right_tip": target}, SolveOptions(tolerance=1e-9))
    assert result.converged
    assert result.pose["right"] == pytest.approx(-result.pose["left"], abs=0.0)
    assert result.pose["left"] > 0.0


def test_limits_of_the_follower_bound_the_leader():
    # right reaches down to -0.025 only, so left stops at 0.025 though its own limit is 0.03
    tree = gripper_arm()
    far = forward(tree, tree.pose(left=0.025))["left_tip"] + np.array([0.0, 0.01, 0.0])
    result = solve(tree, tree.zero_pose(), {"left_tip": far})
    assert not result.converged
    assert result.pose["left"] == pytest.approx(0.025)
    assert result.pose["right"] == pytest.approx(-0.025)
    assert tree.within_limits(result.pose, tol=0.0)


@pytest.mark.parametrize("ordering", [Ordering.TIP_FIRST, Ordering.ROOT_FIRST, Ordering.ALTERNATE])
@pytest.mark.parametrize("case", CASES)
def test_every_result_is_consistent_even_unreachable(case, ordering):
    build, effectors = MIMIC_ARMS[case]
    tree = build()
    rng = np.random.default_rng(3)
    for _ in range(10):
        targets = {e: rng.uniform(-0.6, 0.6, 3) for e in effectors}
        start = Pose(tree.names, rng.uniform(-1.0, 1.0, len(tree)))  # followers off on purpose
        options = SolveOptions(ordering=ordering)
        for result in (solve(tree, start, targets, options), step(tree, start, targets, options)):
            assert consistent(tree, result.pose)
            assert tree.within_limits(result.pose, tol=0.0)


@settings(max_examples=60, deadline=None)
@given(case=st.sampled_from(CASES), seed=st.integers(0, 2**31 - 1), far=st.booleans(),
       tip_first=st.booleans())
def test_a_sweep_never_raises_the_error(case, seed, far, tip_first):
    build, effectors = MIMIC_ARMS[case]
    tree = build()
    rng = np.random.default_rng(seed)
    q = random_reachable(tree, rng)
    points = forward(tree, random_reachable(tree, rng))
    targets = {e: points[e] + (rng.uniform(-0.5, 0.5, 3) if far else 0.0) for e in effectors}
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, targets)
    values = q.tolist()
    before = weighted_error(tree, q, targets)
    for _ in range(3):
        (sweep_tip_first if tip_first else sweep_root_first)(kernel, problem, values)
        after = weighted_error(tree, np.array(values), targets)
        assert after <= before * (1.0 + 1e-12) + 1e-18
        before = after
    assert np.array_equal(tree.complete(np.array(values)), np.array(values))


def test_the_geared_update_is_the_exact_minimum():
    # b turns with a at twice its angle on the same axis: the tip turns by 3 × δa about z, and
    # the closed form must match a fine grid over a's range
    tree = geared()
    kernel = kernel_for(tree)
    target = np.array([0.05, 0.22, 0.0])
    problem = Problem(tree, kernel, {"tip": target})
    q = tree.complete(np.array([0.1, 0.0, 0.4])).tolist()
    n = problem.active.index(tree.index("a"))
    assert problem.coupled[n]
    coupled_update(kernel, problem, q, n, kernel.frames(q))
    best = weighted_error(tree, np.array(q), {"tip": target})
    grid = np.linspace(-1.0, 1.0, 4001)
    errors = [weighted_error(tree, tree.complete(np.array([a, 0.0, 0.4])), {"tip": target}) for a in grid]
    assert best <= min(errors) + 1e-12


def test_followers_are_never_active_joints():
    for build, effectors in MIMIC_ARMS.values():
        tree = build()
        kernel = kernel_for(tree)
        problem = Problem(tree, kernel, {e: (0.1, 0.0, 0.1) for e in effectors})
        followers = {tree.index(n) for n in tree.followers}
        assert not followers & set(problem.active)


def test_a_result_pose_keeps_its_tree_s_followers():
    tree = gripper_arm()
    goal = forward(tree, random_reachable(tree, np.random.default_rng(3)))
    result = solve(tree, tree.zero_pose(), {name: goal[name] for name in tree.effector_names})
    assert result.iterations > 0
    assert result.pose.tree is tree
    assert result.pose == Pose(tree.names, result.pose.q, tree=tree)
