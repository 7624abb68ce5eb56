"""CCD sweeps: the closed-form joint update, monotone error, limits, both orderings."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.model import Effector, Joint, JointKind, JointTree, forward
from robopose.solver.ccd import best_angle, sweep_root_first, sweep_tip_first
from robopose.solver.kernel import kernel_for
from robopose.solver.problem import Problem

SWEEPS = {"tip": sweep_tip_first, "root": sweep_root_first}


def weighted_error(tree, q, targets, weights):
    points = forward(tree, q)
    return sum(weights.get(n, 1.0) * float(np.sum((points[n] - t) ** 2)) for n, t in targets.items())


def test_best_angle_inside_limits_is_the_optimum():
    assert best_angle(0.2, 1.0, 1.0, -3.0, 3.0) == pytest.approx(0.2 + math.pi / 4)


def test_best_angle_wraps_by_whole_turns_into_the_limits():
    # the optimum q + φ = 4.5 lies above the upper limit 3.0; one turn less, -1.78, is inside
    theta = best_angle(2.5, math.cos(2.0), math.sin(2.0), -3.0, 3.0)
    assert theta == pytest.approx(4.5 - 2 * math.pi)


def test_best_angle_picks_the_better_bound():
    # optimum at π (opposite side), limits [-1, 2]: the upper bound 2 is nearer to π than -1 is
    assert best_angle(0.0, -1.0, 0.0, -1.0, 2.0) == 2.0
    # optimum at -2.5: the lower bound -1 is nearer on the circle than 2
    assert best_angle(0.0, math.cos(-2.5), math.sin(-2.5), -1.0, 2.0) == -1.0


def test_best_angle_keeps_the_value_when_the_joint_has_no_effect():
    assert best_angle(0.7, 0.0, 0.0, -1.0, 1.0) == 0.7


@given(
    q=st.floats(-2.0, 2.0),
    phi=st.floats(-math.pi, math.pi),
    lower=st.floats(-4.0, 0.0),
    width=st.floats(0.0, 8.0),
)
def test_best_angle_beats_a_fine_grid(q, phi, lower, width):
    upper = lower + width
    q = min(max(q, lower), upper)
    theta = best_angle(q, math.cos(phi), math.sin(phi), lower, upper)
    assert lower <= theta <= upper
    grid = np.linspace(lower, upper, 2001)
    cost = -math.cos(theta - q - phi)
    assert cost <= np.min(-np.cos(grid - q - phi)) + 1e-9


def test_revolute_update_minimises_several_weighted_targets():
    """One joint, two effectors with weights: the sweep lands on the grid minimum."""
    joint = Joint("yaw", None, axis=(0.3, -0.2, 1.0), lower=-2.0, upper=2.5)
    effectors = [Effector("a", "yaw", (0.3, 0.1, 0.05)), Effector("b", "yaw", (-0.1, 0.2, 0.0))]
    tree = JointTree([joint], effectors)
    targets = {"a": (0.0, 0.3, 0.2), "b": (0.2, -0.1, -0.1)}
    weights = {"a": 1.0, "b": 3.0}
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, targets, weights)
    q = [0.0]
    sweep_tip_first(kernel, problem, q)
    grid = np.linspace(-2.0, 2.5, 4001)
    best = min(weighted_error(tree, np.array([g]), targets, weights) for g in grid)
    assert weighted_error(tree, np.array(q), targets, weights) <= best + 1e-12


def test_prismatic_update_is_the_clamped_projection():
    slide = Joint("slide", None, JointKind.PRISMATIC, axis=(1, 0, 0), lower=-0.1, upper=0.3)
    tree = JointTree([slide], [Effector("p", "slide", (0, 0.1, 0))])
    kernel = kernel_for(tree)
    for target, expected in (((0.2, 0.5, 0.0), 0.2), ((0.7, 0.0, 0.0), 0.3), ((-0.5, 0, 0), -0.1)):
        q = [0.0]
        sweep_tip_first(kernel, Problem(tree, kernel, {"p": target}), q)
        assert q[0] == pytest.approx(expected)


@pytest.mark.parametrize("name", ["planar3", "omx", "figure", "scara", "skew"])
@pytest.mark.parametrize("order", ["tip", "root"])
@given(seed=st.integers(0, 2**31 - 1), far=st.booleans())
def test_a_sweep_never_increases_the_error_and_keeps_limits(arms, draw, name, order, seed, far):
    tree = arms[name]
    rng = np.random.default_rng(seed)
    goal = forward(tree, draw(tree, seed + 1))
    chosen = [n for n in tree.effector_names if rng.random() < 0.7] or [tree.effector_names[0]]
    scale = 3.0 if far else 1.0  # far: some targets out of reach
    targets = {n: goal[n] * scale + rng.normal(0, 0.02, 3) for n in chosen}
    weights = {n: float(rng.uniform(0.1, 5.0)) for n in chosen}
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, targets, weights)
    q = list(draw(tree, seed))
    before = weighted_error(tree, np.array(q), targets, weights)
    for _ in range(3):
        SWEEPS[order](kernel, problem, q)
        after = weighted_error(tree, np.array(q), targets, weights)
        assert after <= before * (1 + 1e-12) + 1e-15
        assert np.all(np.array(q) >= tree.lower) and np.all(np.array(q) <= tree.upper)
        before = after


def test_root_first_carries_the_frames_below_a_moved_joint(arms, draw):
    """Positions the root-first sweep tracks equal a fresh forward pass after the sweep."""
    tree = arms["figure"]
    kernel = kernel_for(tree)
    goal = forward(tree, draw(tree, 5))
    problem = Problem(tree, kernel, {n: goal[n] for n in ("l_hand", "r_hand", "head")})
    q = list(draw(tree, 6))
    tracked = sweep_root_first(kernel, problem, q)
    fresh = forward(tree, np.array(q))
    for (name, point) in zip(problem.names, tracked):
        np.testing.assert_allclose(point, fresh[name], atol=1e-12)
