"""Where a target's direction arrow is and where an effector's axis points; numpy, no pygame.

The arrow is :data:`ARROW_FRACTION` of the arm's reach long; its tip is the handle the editor
drags, on the sphere of that radius around the target.
"""

from __future__ import annotations

import math

import numpy as np

from robopose.model import JointTree, Pose, joint_frames
from robopose.model.transforms import Vec3

#: The arrow's length as a fraction of the arm's reach [m/m].
ARROW_FRACTION = 0.2


def arrow_length(tree: JointTree) -> float:
    """The world length [m] of a target's arrow on ``tree``."""
    return ARROW_FRACTION * max(tree.reach, 1e-6)


def arrow_tip(tree: JointTree, position: Vec3, direction: Vec3) -> np.ndarray:
    """The world point [m] of the tip of the arrow from ``position`` along ``direction``."""
    return np.asarray(position) + arrow_length(tree) * np.asarray(direction)


def effector_axis(tree: JointTree, pose: Pose, effector: str) -> tuple[np.ndarray, np.ndarray]:
    """Where ``effector`` is [m] and the unit world direction its axis points in ``pose``."""
    eff = tree.effector(effector)
    frame = joint_frames(tree, pose)[tree.index(eff.joint)]
    rot = frame[:3, :3]
    return rot @ np.asarray(eff.point) + frame[:3, 3], rot @ np.asarray(eff.direction)


def angle_residual(tree: JointTree, pose: Pose, effector: str, direction: Vec3) -> float:
    """The angle [rad] between ``direction`` and ``effector``'s axis in ``pose``."""
    _, axis = effector_axis(tree, pose, effector)
    return math.acos(min(1.0, max(-1.0, float(axis @ np.asarray(direction)))))
