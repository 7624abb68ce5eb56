"""Problem set-up: names, weights, target points and which joints take part."""

import math

import pytest

from robopose.errors import ModelError, UnknownNameError
from robopose.solver.kernel import kernel_for
from robopose.solver.problem import Problem


def test_unknown_effector_lists_the_known_ones(arms):
    tree = arms["figure"]
    with pytest.raises(UnknownNameError) as caught:
        Problem(tree, kernel_for(tree), {"left_hand": (0, 0, 0)})
    assert "left_hand" in str(caught.value)
    for name in ("head", "l_hand", "r_hand"):
        assert name in str(caught.value)


def test_weight_for_an_untargeted_effector_is_an_error(arms):
    tree = arms["figure"]
    with pytest.raises(UnknownNameError, match="r_hand"):
        Problem(tree, kernel_for(tree), {"l_hand": (0, 0, 0)}, {"r_hand": 2.0})


@pytest.mark.parametrize("weight", [-1.0, math.nan, math.inf])
def test_bad_weights_are_rejected(arms, weight):
    tree = arms["figure"]
    with pytest.raises(ModelError, match="weight"):
        Problem(tree, kernel_for(tree), {"l_hand": (0, 0, 0)}, {"l_hand": weight})


@pytest.mark.parametrize("point", [(0, 0), (0, 0, math.nan), "abc", None])
def test_bad_target_points_are_rejected(arms, point):
    tree = arms["planar3"]
    with pytest.raises(ModelError, match="tip"):
        Problem(tree, kernel_for(tree), {"tip": point})


def test_only_joints_above_targeted_effectors_take_part(arms):
    tree = arms["figure"]
    problem = Problem(tree, kernel_for(tree), {"l_hand": (0, 0, 0)})
    active = {tree.names[j] for j in problem.active}
    assert active == {"waist", "spine", "l_shoulder", "l_elbow", "l_wrist"}


def test_zero_weight_targets_take_no_part(arms):
    tree = arms["figure"]
    problem = Problem(tree, kernel_for(tree), {"l_hand": (0, 0, 0), "head": (0, 1, 0)}, {"head": 0.0})
    assert "neck" not in {tree.names[j] for j in problem.active}


def test_targets_beyond_the_chain_length_are_flagged(arms):
    tree = arms["planar3"]
    kernel = kernel_for(tree)
    assert Problem(tree, kernel, {"tip": (0.71, 0, 0)}).unreachable(kernel)
    assert not Problem(tree, kernel, {"tip": (0.69, 0, 0)}).unreachable(kernel)
