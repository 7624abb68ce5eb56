"""The one-point polish takes the general polish's steps: the same poses, costs and step counts."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.model import Effector, Joint, JointTree, forward
from robopose.solver.kernel import kernel_for
from robopose.solver.polish import polish
from robopose.solver.polish_point import applies, polish_point
from robopose.solver.problem import Problem
from robopose.solver.target import Target

ONE_POINT = {"planar3": "tip", "omx": "end_effector", "scara": "tool", "skew": "tip"}


def gap_arm() -> JointTree:
    """A yaw joint whose range is a little under a turn, as a servo's: the polish wraps past it."""
    joints = [Joint("yaw", None, axis=(0.0, 0.0, 1.0), lower=-3.1, upper=3.1),
              Joint("pitch", "yaw", axis=(0.0, 1.0, 0.0), origin_xyz=(0.1, 0.0, 0.0), lower=-1.0, upper=1.0)]
    return JointTree(joints, [Effector("tip", "pitch", (0.2, 0.0, 0.0))])


def both(tree: JointTree, name: str, start: list[float], goal, steps: int = 30):
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, {name: goal})
    assert applies(problem)
    tol = 1e-9 * tree.reach
    q1, q2 = list(start), list(start)
    general = polish(kernel, problem, q1, tol, steps)
    point = polish_point(kernel, problem, q2, tol, steps)
    return (q1, general), (q2, point)


def same(a, b) -> None:
    (q1, (cost1, worst1, steps1, e1)), (q2, (cost2, worst2, steps2, e2)) = a, b
    assert steps1 == steps2
    np.testing.assert_allclose(q2, q1, rtol=1e-12, atol=1e-12)
    assert cost2 == pytest.approx(cost1, rel=1e-9, abs=1e-300)
    assert worst2 == pytest.approx(worst1, rel=1e-9, abs=1e-300)
    np.testing.assert_allclose(e2, e1, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", sorted(ONE_POINT))
@settings(max_examples=40)
@given(seed=st.integers(0, 2**31 - 1), scale=st.sampled_from([0.3, 1.0, 1.5]))
def test_the_same_steps_as_the_general_polish(arms, draw, name, seed, scale):
    """Reachable targets (scale 1), and targets the limits or the reach keep it from (the active
    set and the stops)."""
    tree = arms[name]
    effector = ONE_POINT[name]
    goal = forward(tree, draw(tree, seed))[effector] * scale
    start = tree.clip(draw(tree, seed + 1)).tolist()
    same(*both(tree, effector, start, goal))


def test_the_same_steps_through_a_servo_s_gap():
    tree = gap_arm()
    rng = np.random.default_rng(5)
    for _ in range(40):
        start = [float(rng.choice([-3.1, 3.1])), float(rng.uniform(-1.0, 1.0))]
        goal = forward(tree, [float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(-1.0, 1.0))])["tip"]
        same(*both(tree, "tip", start, goal))


def test_applies_to_one_point_only(arms):
    tree = arms["figure"]
    kernel = kernel_for(tree)
    goal = forward(tree, tree.zero_pose())
    assert not applies(Problem(tree, kernel, {"l_hand": goal["l_hand"], "r_hand": goal["r_hand"]}))
    assert not applies(Problem(tree, kernel, {"head": Target(goal["head"], direction=(0.0, 1.0, 0.0))}))
    assert applies(Problem(tree, kernel, {"head": goal["head"]}))
