"""The one-point CCD sweeps do the general sweeps' arithmetic: the same joint values and position."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.model import forward
from robopose.solver.ccd import sweep_root_first, sweep_tip_first
from robopose.solver.ccd_point import sweep_root_first_point, sweep_tip_first_point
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
