"""Forward kinematics with mimic joints: followers move with their leaders."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.model import Effector, Joint, JointTree, Mimic, forward, joint_frames
from tests.model.mimic_arms import MIMIC_ARMS, gripper_arm


def planar_geared(multiplier: float, offset: float) -> JointTree:
    return JointTree(
        [
            Joint("a", lower=-2.0, upper=2.0),
            Joint("b", "a", origin_xyz=(0.3, 0, 0), lower=-10.0, upper=10.0,
                  mimic=Mimic("a", multiplier, offset)),
        ],
        [Effector("tip", "b", (0.2, 0, 0))],
    )


@pytest.mark.parametrize(("a", "multiplier", "offset"),
                         [(0.4, 2.0, 0.1), (-1.1, -0.5, 0.3), (0.0, 1.0, -0.7)])
def test_planar_follower_matches_hand_computation(a, multiplier, offset):
    tree = planar_geared(multiplier, offset)
    b = multiplier * a + offset
    expected = (0.3 * math.cos(a) + 0.2 * math.cos(a + b), 0.3 * math.sin(a) + 0.2 * math.sin(a + b), 0.0)
    # whatever the array says for the follower, the leader decides
    for q in ([a, b], [a, 123.0]):
        assert forward(tree, np.array(q))["tip"] == pytest.approx(expected, abs=1e-15)
    assert forward(tree, tree.pose(a=a))["tip"] == pytest.approx(expected, abs=1e-15)


def test_gripper_fingers_open_symmetrically():
    tree = gripper_arm()
    # pitch 0, yaw 0: fingers at x = 0.2 + 0.05, z = 0.1, y = ±d
    points = forward(tree, tree.pose(left=0.012))
    assert points["left_tip"] == pytest.approx((0.25, 0.012, 0.1), abs=1e-15)
    assert points["right_tip"] == pytest.approx((0.25, -0.012, 0.1), abs=1e-15)
    # yaw π/2 turns both about z: (x, y) → (−y, x)
    points = forward(tree, tree.pose(yaw=math.pi / 2, left=0.012))
    assert points["right_tip"] == pytest.approx((0.012, 0.25, 0.1), abs=1e-15)


def without_mimic(tree: JointTree) -> JointTree:
    return JointTree([replace(j, mimic=None, lower=-math.inf if j.kind.value == "revolute" else -1.0,
                              upper=math.inf if j.kind.value == "revolute" else 1.0)
                      for j in tree.joints], tree.effectors)


@settings(max_examples=80, deadline=None)
@given(case=st.sampled_from(sorted(MIMIC_ARMS)),
       values=st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4))
def test_frames_equal_those_of_the_completed_values_on_a_free_tree(case, values):
    tree = MIMIC_ARMS[case][0]()
    q = np.array(values[: len(tree)], dtype=float)
    free = without_mimic(tree)
    np.testing.assert_array_equal(joint_frames(tree, q), joint_frames(free, tree.complete(q)))
    # moving a leader moves the frames of its followers exactly as the rule says
    for name in tree.followers:
        leader = tree.leader_of(name)
        assert leader is not None
        moved = q.copy()
        moved[tree.index(leader)] += 0.1
        rule = tree.mimic(name)
        assert rule is not None
        completed = tree.complete(moved)
        assert completed[tree.index(name)] == rule.value(moved[tree.index(leader)])
