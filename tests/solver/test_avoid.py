"""solve(..., SolveOptions(avoid_collisions=...)): the result keeps its clearance where it can."""

import numpy as np
import pytest

from robopose.collision import CollisionChecker
from robopose.model import joint_frames
from robopose.model.collision_spec import Box, CollisionSpec, KeepOut
from robopose.solver import CollisionAvoidance, SolveOptions, solve
from tests.helpers import planar_chain

TREE = planar_chain((0.3, 0.25, 0.15))
START = TREE.pose(j1=0.3, j2=0.6, j3=0.4)
TARGET = {"tip": (0.45, 0.25, 0.0)}


def _avoidance(centre) -> CollisionAvoidance:
    post = KeepOut("post", Box((0.04, 0.04, 0.2), tuple(centre)))
    return CollisionAvoidance(CollisionChecker(TREE, CollisionSpec(radius=0.01, floor=None, boxes=(post,))))


def test_a_post_on_the_plain_solutions_elbow_is_walked_around():
    plain = solve(TREE, START, TARGET)
    avoid = _avoidance(joint_frames(TREE, plain.pose)[1][:3, 3])  # a post where its elbow is
    assert plain.converged and avoid.clearance(plain.pose.q) < 0 and plain.clearance is None
    result = solve(TREE, START, TARGET, SolveOptions(avoid_collisions=avoid))
    assert result.converged and result.errors["tip"] <= 1e-5 * TREE.reach
    assert result.clearance == pytest.approx(avoid.clearance(result.pose.q))
    assert result.clearance > avoid.margin


def test_a_target_inside_the_post_is_not_converged_and_says_its_clearance():
    avoid = _avoidance((0.45, 0.25, 0.0))
    result = solve(TREE, START, TARGET, SolveOptions(avoid_collisions=avoid, restarts=6))
    assert not result.converged
    assert result.clearance is not None and result.clearance > avoid.margin  # it stayed out


def test_converged_results_always_keep_the_margin():
    avoid = _avoidance((0.35, 0.1, 0.0))
    rng = np.random.default_rng(4)
    converged = 0
    for seed in range(8):
        target = {"tip": (*rng.uniform(-0.5, 0.5, 2), 0.0)}
        result = solve(TREE, START, target, SolveOptions(avoid_collisions=avoid, restarts=10, seed=seed))
        converged += result.converged
        assert not result.converged or result.clearance > avoid.margin
    assert converged >= 4


def test_a_drag_towards_the_post_stops_outside_it():
    # A target 3 cm away (a drag: polished straight away) inside a small post; the polish
    # refuses every step into it, so no attempt ends in contact.
    start = TREE.pose(j1=0.2, j2=-0.4, j3=0.2)
    tip = (joint_frames(TREE, start)[2] @ [0.15, 0, 0, 1])[:3]
    goal = tip + np.array([0.0, -0.03, 0.0])
    post = KeepOut("post", Box((0.01, 0.01, 0.2), tuple(goal)))
    avoid = CollisionAvoidance(CollisionChecker(TREE, CollisionSpec(radius=0.01, floor=None, boxes=(post,))))
    assert avoid.clear(start.q)
    result = solve(TREE, start, {"tip": tuple(goal)}, SolveOptions(avoid_collisions=avoid, restarts=0))
    assert not result.converged and result.clearance > avoid.margin
