"""Arms built in code for the ui tests (the bundled configs are not needed to test drawing)."""

import math

import pytest

from robopose.model import Effector, Joint, JointKind, JointTree


def omx_tree() -> JointTree:
    """An OpenMANIPULATOR-X-like arm: yaw, three pitch joints and a prismatic gripper."""
    joints = [
        Joint("joint1", None, JointKind.REVOLUTE, (0, 0, 1), (0.012, 0, 0.017), lower=-math.pi,
              upper=math.pi),
        Joint("joint2", "joint1", JointKind.REVOLUTE, (0, 1, 0), (0, 0, 0.0595), lower=-2.05,
              upper=1.57),
        Joint("joint3", "joint2", JointKind.REVOLUTE, (0, 1, 0), (0.024, 0, 0.128), lower=-1.67,
              upper=1.53),
        Joint("joint4", "joint3", JointKind.REVOLUTE, (0, 1, 0), (0.124, 0, 0), lower=-1.8,
              upper=2.0),
        Joint("gripper", "joint4", JointKind.PRISMATIC, (0, 1, 0), (0.0817, 0.021, 0),
              lower=-0.010, upper=0.019),
    ]
    effectors = [Effector("end_effector", "joint4", (0.126, 0, 0)),
                 Effector("gripper", "gripper", (0.02, 0, 0))]
    return JointTree(joints, effectors)


def planar_tree() -> JointTree:
    """Three revolute joints about z in a row, effector ``tip``."""
    joints = [
        Joint("j1", None, JointKind.REVOLUTE, (0, 0, 1), (0, 0, 0), lower=-2.5, upper=2.5),
        Joint("j2", "j1", JointKind.REVOLUTE, (0, 0, 1), (0.1, 0, 0), lower=-2.5, upper=2.5),
        Joint("j3", "j2", JointKind.REVOLUTE, (0, 0, 1), (0.1, 0, 0), lower=-2.5, upper=2.5),
    ]
    return JointTree(joints, [Effector("tip", "j3", (0.08, 0, 0))])


@pytest.fixture
def omx() -> JointTree:
    return omx_tree()


@pytest.fixture
def planar() -> JointTree:
    return planar_tree()
