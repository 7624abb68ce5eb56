"""Arms the solver tests run on, built in code (session-scoped, so hypothesis can share them)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robopose.model import Effector, Joint, JointKind, JointTree
from robopose.solver.backend import compiled_installed, solver_backend

Y = (0.0, 1.0, 0.0)


def planar3() -> JointTree:
    joints = [
        Joint("j1", None, lower=-math.pi, upper=math.pi),
        Joint("j2", "j1", origin_xyz=(0.3, 0, 0), lower=-2.5, upper=2.5),
        Joint("j3", "j2", origin_xyz=(0.25, 0, 0), lower=-2.5, upper=2.5),
    ]
    return JointTree(joints, [Effector("tip", "j3", (0.15, 0, 0))])


def omx() -> JointTree:
    joints = [
        Joint("joint1", None, origin_xyz=(0.012, 0, 0), lower=-math.pi, upper=math.pi),
        Joint("joint2", "joint1", axis=Y, origin_xyz=(0, 0, 0.0595), lower=-1.5, upper=1.5),
        Joint("joint3", "joint2", axis=Y, origin_xyz=(0.024, 0, 0.128), lower=-1.5, upper=1.4),
        Joint("joint4", "joint3", axis=Y, origin_xyz=(0.124, 0, 0), lower=-1.7, upper=1.97),
        Joint("gripper", "joint4", JointKind.PRISMATIC, axis=Y, origin_xyz=(0.0817, 0.021, 0),
              lower=-0.010, upper=0.019),
    ]
    effectors = [Effector("end_effector", "joint4", (0.126, 0, 0)), Effector("gripper", "gripper")]
    return JointTree(joints, effectors)


def figure() -> JointTree:
    """A planar torso with a prismatic spine and two 3-link arms; head and both hands."""
    joints = [
        Joint("waist", None, lower=-1.2, upper=1.2),
        Joint("spine", "waist", JointKind.PRISMATIC, axis=(0, 1, 0), origin_xyz=(0, 0.3, 0),
              lower=-0.05, upper=0.1),
        Joint("neck", "spine", origin_xyz=(0, 0.15, 0), lower=-0.8, upper=0.8),
    ]
    for side, sign in (("l", -1.0), ("r", 1.0)):
        joints += [
            Joint(f"{side}_shoulder", "spine", origin_xyz=(sign * 0.12, 0.1, 0), lower=-2.6, upper=2.6),
            Joint(f"{side}_elbow", f"{side}_shoulder", origin_xyz=(sign * 0.2, 0, 0), lower=-2.2, upper=2.2),
            Joint(f"{side}_wrist", f"{side}_elbow", origin_xyz=(sign * 0.16, 0, 0), lower=-1.5, upper=1.5),
        ]
    effectors = [
        Effector("head", "neck", (0, 0.1, 0)),
        Effector("l_hand", "l_wrist", (-0.08, 0, 0)),
        Effector("r_hand", "r_wrist", (0.08, 0, 0)),
    ]
    return JointTree(joints, effectors)


def scara() -> JointTree:
    joints = [
        Joint("j1", None, origin_xyz=(0, 0, 0.35), lower=-2.6, upper=2.6),
        Joint("j2", "j1", origin_xyz=(0.25, 0, 0), lower=-2.4, upper=2.4),
        Joint("lift", "j2", JointKind.PRISMATIC, axis=(0, 0, -1), origin_xyz=(0.2, 0, 0),
              lower=0.0, upper=0.2),
        Joint("wrist", "lift", lower=-math.pi, upper=math.pi),
    ]
    return JointTree(joints, [Effector("tool", "wrist", (0.05, 0, -0.03))])


def skew() -> JointTree:
    """A 3D arm with tilted origins, oblique axes and a continuous joint (tests general frames)."""
    joints = [
        Joint("a", None, axis=(0, 0, 1), origin_xyz=(0.05, -0.02, 0.1), origin_rpy=(0.1, -0.2, 0.3),
              lower=-math.inf, upper=math.inf),
        Joint("b", "a", axis=(1, 1, 0), origin_xyz=(0.0, 0.03, 0.2), origin_rpy=(0.4, 0.0, -0.5),
              lower=-2.0, upper=2.0),
        Joint("c", "b", JointKind.FIXED, origin_xyz=(0.1, 0, 0), origin_rpy=(0, 0.3, 0)),
        Joint("d", "c", axis=(0, 1, 1), origin_xyz=(0.15, 0.01, 0.0), origin_rpy=(-0.2, 0.1, 0.2),
              lower=-2.2, upper=1.8),
        Joint("e", "d", JointKind.PRISMATIC, axis=(1, 0, 0.2), origin_xyz=(0.1, 0, 0), lower=0.0,
              upper=0.08),
    ]
    return JointTree(joints, [Effector("tip", "e", (0.05, 0.02, -0.01)), Effector("mid", "c", (0, 0.05, 0))])


ARMS = {"planar3": planar3, "omx": omx, "figure": figure, "scara": scara, "skew": skew}


@pytest.fixture(scope="session")
def arms() -> dict[str, JointTree]:
    return {name: build() for name, build in ARMS.items()}


def random_q(tree: JointTree, seed: int) -> np.ndarray:
    """A uniformly random in-limit configuration (continuous joints within one turn)."""
    rng = np.random.default_rng(seed)
    lo = np.maximum(tree.lower, -math.pi)
    hi = np.minimum(tree.upper, math.pi)
    return rng.uniform(lo, hi)


@pytest.fixture(scope="session")
def draw():
    return random_q


BACKENDS = [
    "python",
    pytest.param("compiled", marks=pytest.mark.skipif(
        not compiled_installed(), reason="numba is not installed (pip install '.[fast]')")),
]


@pytest.fixture(scope="module", params=BACKENDS)
def backend(request):
    """The solver's attempts in Python, then compiled: a module that uses it runs once each way
    (module-scoped, so hypothesis examples share it)."""
    with solver_backend(request.param):
        yield request.param
