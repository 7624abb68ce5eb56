import math

import numpy as np
import pytest

from robopose.model import Effector, Joint, JointTree, forward, joint_frames
from robopose.model.transforms import axis_angle_matrix, matrix_rpy, rpy_matrix
from tests.helpers import planar_chain, scara


def test_planar_chain_against_hand_computation():
    tree = planar_chain((0.3, 0.25, 0.15))
    q = [0.3, -0.5, 0.9]
    a1, a2, a3 = 0.3, 0.3 - 0.5, 0.3 - 0.5 + 0.9
    expected = [
        0.3 * math.cos(a1) + 0.25 * math.cos(a2) + 0.15 * math.cos(a3),
        0.3 * math.sin(a1) + 0.25 * math.sin(a2) + 0.15 * math.sin(a3),
        0.0,
    ]
    np.testing.assert_allclose(forward(tree, tree.pose(dict(zip(tree.names, q))))["tip"], expected,
                               atol=1e-12)


def test_openmanipulator_like_pitch_chain():
    tree = JointTree(
        [
            Joint("joint1", None, "revolute", (0, 0, 1), (0.012, 0, 0)),
            Joint("joint2", "joint1", "revolute", (0, 1, 0), (0, 0, 0.0595), lower=-1.5, upper=1.5),
            Joint("joint3", "joint2", "revolute", (0, 1, 0), (0.024, 0, 0.128), lower=-1.5, upper=1.4),
            Joint("joint4", "joint3", "revolute", (0, 1, 0), (0.124, 0, 0), lower=-1.7, upper=1.97),
        ],
        [Effector("end_effector", "joint4", (0.126, 0, 0))],
    )
    np.testing.assert_allclose(forward(tree, tree.zero_pose())["end_effector"],
                               [0.012 + 0.024 + 0.124 + 0.126, 0, 0.0595 + 0.128])
    # joint1 a quarter turn: the arm points along +y.
    np.testing.assert_allclose(forward(tree, tree.pose(joint1=math.pi / 2))["end_effector"],
                               [0.012, 0.274, 0.1875], atol=1e-12)
    # joint2 pitched forward by 1.5 rad about y: the upper arm leans towards +x.
    tip = forward(tree, tree.pose(joint2=1.5))["end_effector"]
    c, s = math.cos(1.5), math.sin(1.5)
    upper = np.array([0.024 * c + 0.128 * s, 0, -0.024 * s + 0.128 * c])
    fore = np.array([0.25 * c, 0, -0.25 * s])
    np.testing.assert_allclose(tip, np.array([0.012, 0, 0.0595]) + upper + fore, atol=1e-12)


def test_prismatic_moves_along_its_axis_in_the_parent_rotated_frame():
    tree = scara()
    base = forward(tree, tree.zero_pose())["tool"]
    lowered = forward(tree, tree.pose(lift=0.2))["tool"]
    np.testing.assert_allclose(lowered - base, [0, 0, -0.2], atol=1e-12)


def test_frames_are_rigid_transforms():
    tree = scara()
    frames = joint_frames(tree, tree.pose(shoulder=0.4, elbow=-1.0, lift=0.1, wrist=2.0))
    for f in frames:
        np.testing.assert_allclose(f[:3, :3] @ f[:3, :3].T, np.eye(3), atol=1e-12)
        assert f[3].tolist() == [0, 0, 0, 1]


@pytest.mark.parametrize("rpy", [(0.1, 0.2, 0.3), (-1.0, 0.5, 2.5), (3.0, -1.2, -0.4)])
def test_rpy_round_trip(rpy):
    np.testing.assert_allclose(matrix_rpy(rpy_matrix(*rpy)), rpy, atol=1e-12)


def test_rpy_matches_axis_rotations():
    r = rpy_matrix(0.3, 0.0, 0.0)
    np.testing.assert_allclose(r, axis_angle_matrix(np.array([1.0, 0, 0]), 0.3))
    r = rpy_matrix(0.0, 0.0, 0.7)
    np.testing.assert_allclose(r, axis_angle_matrix(np.array([0, 0, 1.0]), 0.7))
