"""Arms with mimic joints, built in code, shared by the model, solver, motion and driver tests."""

from __future__ import annotations

import math

from robopose.model import Effector, Joint, JointKind, JointTree, Mimic

P = JointKind.PRISMATIC
Y = (0.0, 1.0, 0.0)


def gripper_arm() -> JointTree:
    """A yaw and a pitch joint, then a parallel gripper: ``right`` mirrors ``left`` (× −1)."""
    return JointTree(
        [
            Joint("yaw", lower=-math.pi, upper=math.pi),
            Joint("pitch", "yaw", axis=Y, origin_xyz=(0, 0, 0.1), lower=-1.5, upper=1.5),
            Joint("left", "pitch", P, axis=Y, origin_xyz=(0.2, 0, 0), lower=0.0, upper=0.03),
            Joint("right", "pitch", P, axis=Y, origin_xyz=(0.2, 0, 0), lower=-0.025, upper=0.0,
                  mimic=Mimic("left", -1.0)),
        ],
        [Effector("left_tip", "left", (0.05, 0, 0)), Effector("right_tip", "right", (0.05, 0, 0))],
    )


def coupled_finger() -> JointTree:
    """A turntable and a three-link finger whose two outer joints follow its first (not coaxial)."""
    return JointTree(
        [
            Joint("base", lower=-math.pi, upper=math.pi),
            Joint("j1", "base", axis=Y, origin_xyz=(0, 0, 0.1), lower=-1.5, upper=1.5),
            Joint("j2", "j1", axis=Y, origin_xyz=(0.2, 0, 0), lower=-2.0, upper=2.0,
                  mimic=Mimic("j1", 1.0, 0.2)),
            Joint("j3", "j2", axis=Y, origin_xyz=(0.15, 0, 0), lower=-2.0, upper=2.0,
                  mimic=Mimic("j2", -0.5)),
        ],
        [Effector("tip", "j3", (0.1, 0, 0))],
    )


def geared() -> JointTree:
    """A planar arm whose second joint sits on the first's axis and turns twice as far."""
    return JointTree(
        [
            Joint("a", lower=-1.0, upper=1.0),
            Joint("b", "a", lower=-3.0, upper=3.0, mimic=Mimic("a", 2.0)),
            Joint("c", "b", origin_xyz=(0.2, 0, 0), lower=-2.0, upper=2.0),
        ],
        [Effector("tip", "c", (0.1, 0, 0))],
    )


def follower_above() -> JointTree:
    """A follower nearer the base than its leader: ``swing`` follows ``elbow`` at half its angle."""
    return JointTree(
        [
            Joint("swing", lower=-3.0, upper=3.0, mimic=Mimic("elbow", 0.5)),
            Joint("lift", "swing", axis=Y, origin_xyz=(0.2, 0, 0), lower=-2.0, upper=2.0),
            Joint("elbow", "lift", origin_xyz=(0.2, 0, 0), lower=-2.0, upper=2.0),
        ],
        [Effector("tip", "elbow", (0.1, 0, 0))],
    )


MIMIC_ARMS = {
    "gripper": (gripper_arm, ("left_tip", "right_tip")),
    "gripper_follower_only": (gripper_arm, ("right_tip",)),
    "finger": (coupled_finger, ("tip",)),
    "geared": (geared, ("tip",)),
    "follower_above": (follower_above, ("tip",)),
}
