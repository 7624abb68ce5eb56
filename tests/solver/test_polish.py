"""The damped least-squares polish: its small linear algebra, convergence and limits."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.model import Effector, Joint, JointTree, forward
from robopose.solver.damped import DampedSystem, cholesky_solve, damped_step
from robopose.solver.kernel import kernel_for
from robopose.solver.polish import polish
from robopose.solver.problem import Problem


@given(seed=st.integers(0, 2**31 - 1), n=st.integers(1, 8))
def test_cholesky_solve_matches_numpy(seed, n):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    m = a @ a.T + 0.1 * np.eye(n)
    b = rng.normal(size=n)
    x = cholesky_solve(m.tolist(), b.tolist())
    np.testing.assert_allclose(x, np.linalg.solve(m, b), rtol=1e-8, atol=1e-10)


def test_cholesky_solve_rejects_an_indefinite_matrix():
    assert cholesky_solve([[1.0, 2.0], [2.0, 1.0]], [1.0, 1.0]) is None


@given(seed=st.integers(0, 2**31 - 1), rows=st.integers(1, 9), cols=st.integers(1, 9))
def test_damped_step_is_the_regularised_least_squares_solution(seed, rows, cols):
    """Task-space and joint-space forms agree with the normal equations."""
    rng = np.random.default_rng(seed)
    j = rng.normal(size=(rows, cols))
    r = rng.normal(size=rows)
    lam = 0.05
    dq = damped_step([list(c) for c in j.T], r.tolist(), lam)
    expected = np.linalg.solve(j.T @ j + lam * np.eye(cols), j.T @ r)
    np.testing.assert_allclose(dq, expected, rtol=1e-7, atol=1e-9)


def test_polish_converges_quadratically_near_a_solution(arms, draw):
    tree = arms["omx"]
    kernel = kernel_for(tree)
    q_goal = draw(tree, 3)
    goal = forward(tree, q_goal)["end_effector"]
    problem = Problem(tree, kernel, {"end_effector": goal})
    q = list(q_goal + 0.05)
    _, worst, steps, _ = polish(kernel, problem, q, 1e-10, 30)
    assert worst <= 1e-10
    assert steps <= 6
    assert np.linalg.norm(forward(tree, np.array(q))["end_effector"] - goal) <= 1e-10


def test_polish_holds_the_limits_against_a_target_beyond_them(arms):
    """planar3 folded against its elbow limits: the polish stops on the bounds, never past them."""
    tree = arms["planar3"]
    kernel = kernel_for(tree)
    # The limits keep the tip at least 0.0298 m from the base, so a target at the base is out of reach.
    problem = Problem(tree, kernel, {"tip": (0.0, 0.0, 0.0)})
    q = [0.1, 2.4, 2.4]
    _, worst, _, _ = polish(kernel, problem, q, 1e-9, 50)
    assert all(lo <= v <= hi for v, lo, hi in zip(q, tree.lower, tree.upper))
    assert 0.0298 - 1e-4 <= worst < 0.1


def test_polish_passes_the_gap_of_a_joint_that_turns_almost_fully():
    """A yaw limited to [−π, π − 0.01] (a servo's range): the way to a target just past the upper
    bound is through the gap, which the polish takes as a value just above the lower bound."""
    yaw = Joint("yaw", None, lower=-math.pi, upper=math.pi - 0.01)
    tree = JointTree([yaw], [Effector("tip", "yaw", (1, 0, 0))])
    kernel = kernel_for(tree)
    goal = math.pi + 0.05
    problem = Problem(tree, kernel, {"tip": (math.cos(goal), math.sin(goal), 0.0)})
    q = [math.pi - 0.01]
    _, worst, _, _ = polish(kernel, problem, q, 1e-9, 30)
    assert worst <= 1e-9
    assert q[0] == pytest.approx(goal - 2 * math.pi)


@given(seed=st.integers(0, 2**31 - 1), rows=st.integers(1, 9), cols=st.integers(1, 9))
def test_a_damped_system_takes_damped_step_s_steps_for_any_damping(seed, rows, cols):
    """The polish retries a step with more damping on one system: bit for bit the same steps."""
    rng = np.random.default_rng(seed)
    columns = [list(c) for c in rng.normal(size=(cols, rows))]
    r = rng.normal(size=rows).tolist()
    system = DampedSystem(columns, r)
    for lam in (1e-9, 1e-4, 0.1, 10.0, 1e5):
        assert system.step(lam) == damped_step(columns, r, lam)
