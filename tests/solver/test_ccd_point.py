"""The one-point CCD sweeps do the general sweeps' arithmetic: the same joint values and position."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.model import forward
from robopose.solver import Ordering, SolveOptions, solve
from robopose.solver.ccd import sweep_root_first, sweep_tip_first
from robopose.solver.ccd_point import (
    root_first_frames,
    root_first_sweeps,
    settled,
    sweep_root_first_point,
    sweep_tip_first_point,
)
from robopose.solver.kernel import kernel_for
from robopose.solver.problem import Problem

ONE_POINT = {"planar3": "tip", "omx": "end_effector", "scara": "tool", "skew": "tip", "figure": "l_hand"}
PAIRS = [(sweep_root_first, sweep_root_first_point), (sweep_tip_first, sweep_tip_first_point)]


@pytest.mark.parametrize(("general", "point"), PAIRS)
@pytest.mark.parametrize("name", sorted(ONE_POINT))
@settings(max_examples=30)
@given(seed=st.integers(0, 2**31 - 1), scale=st.sampled_from([0.0, 0.5, 1.0, 2.0]))
def test_the_same_sweeps_as_the_general_ones(arms, draw, name, general, point, seed, scale):
    """From random starts and from the zero pose (a straight arm: signed zeros, no moves), towards
    reachable, shrunk and unreachable targets."""
    tree = arms[name]
    kernel = kernel_for(tree)
    effector = ONE_POINT[name]
    problem = Problem(tree, kernel, {effector: forward(tree, draw(tree, seed))[effector] * scale})
    for start in (tree.clip(draw(tree, seed + 1)).tolist(), tree.zero_pose().q.tolist()):
        q1, q2 = list(start), list(start)
        for _ in range(3):
            e1, e2 = general(kernel, problem, q1), point(kernel, problem, q2)
            assert q1 == q2
            assert e1 == e2
            assert np.isfinite(q2).all()


def test_a_straight_scara_arm_aimed_at_its_target_is_settled(arms):
    """Root-first from the straight zero pose: the arm points at the target and no joint, alone
    or in a Gauss–Newton step, can shorten it; an attempt ends there, the tip-first one solves."""
    tree = arms["scara"]
    kernel = kernel_for(tree)
    targets = {"tool": (0.2, 0.25, 0.2)}
    problem = Problem(tree, kernel, targets)
    q = tree.zero_pose().q.tolist()
    e, pos, axes = root_first_frames(kernel, problem, q)
    assert settled(kernel, problem, e, pos, axes)
    assert [e] == sweep_root_first_point(kernel, problem, tree.zero_pose().q.tolist())
    result = solve(tree, tree.zero_pose(), targets)
    assert result.converged and result.restarts == 1
    polished = solve(tree, tree.zero_pose(), targets, SolveOptions(ordering=Ordering.ROOT_FIRST, restarts=0))
    assert not polished.converged and polished.iterations == 1  # one sweep, nothing after it


@pytest.mark.parametrize("name", sorted(ONE_POINT))
def test_a_sweep_that_leaves_a_pull_is_not_settled(arms, draw, name):
    tree = arms[name]
    kernel = kernel_for(tree)
    effector = ONE_POINT[name]
    unsettled = 0
    for seed in range(20):
        problem = Problem(tree, kernel, {effector: forward(tree, draw(tree, seed))[effector]})
        q = tree.clip(draw(tree, seed + 100)).tolist()
        e, pos, axes = root_first_frames(kernel, problem, q)
        unsettled += not settled(kernel, problem, e, pos, axes)
    assert unsettled >= 15


@pytest.mark.parametrize("name", sorted(ONE_POINT))
def test_the_frames_root_first_sweeps_carry_are_the_pose_s(arms, draw, name):
    """What the polish takes in place of a forward pass: the active joints' origins and axes as
    the sweeps carried them, and the position, agree with the pose's own frames to rounding."""
    tree = arms[name]
    kernel = kernel_for(tree)
    effector = ONE_POINT[name]
    for seed in range(10):
        problem = Problem(tree, kernel, {effector: forward(tree, draw(tree, seed))[effector]})
        q = tree.clip(draw(tree, seed + 100)).tolist()
        sweeps, _, (_, pos, axes), (e, _, _) = root_first_sweeps(kernel, problem, q, 1e-9, 2, 0.05)
        assert 1 <= sweeps <= 2
        _, fresh_pos, fresh_axes = kernel.frames(q)
        for j in problem.active:
            np.testing.assert_allclose(pos[j], fresh_pos[j], atol=1e-12)
            np.testing.assert_allclose(axes[j], fresh_axes[j], atol=1e-12)
        np.testing.assert_allclose(e, problem.positions(kernel, *kernel.frames(q)[:2]), atol=1e-12)
