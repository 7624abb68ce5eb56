"""Forward kinematics: world frames of every joint and positions of every effector [m]."""

from __future__ import annotations

import numpy as np

from robopose.model.joint import JointKind
from robopose.model.pose import Pose
from robopose.model.transforms import axis_angle_matrix
from robopose.model.tree import JointTree


def joint_frames(tree: JointTree, pose: Pose | np.ndarray, base: np.ndarray | None = None):
    """World transform of each joint's frame after its motion, shape (N, 4, 4).

    ``base`` is the transform of the arm's base in the world (identity by default).
    """
    q = tree.check_pose(pose)
    base = np.eye(4) if base is None else np.asarray(base, dtype=float)
    frames = np.empty((len(tree), 4, 4))
    origins, axes, parents, kinds = tree.origins, tree.axes, tree.parent_indices, tree.kinds
    for i in range(len(tree)):
        local = origins[i].copy()
        kind = kinds[i]
        if kind is JointKind.REVOLUTE:
            local[:3, :3] = local[:3, :3] @ axis_angle_matrix(axes[i], q[i])
        elif kind is JointKind.PRISMATIC:
            local[:3, 3] += local[:3, :3] @ (axes[i] * q[i])
        parent = parents[i]
        frames[i] = (frames[parent] if parent >= 0 else base) @ local
    return frames


def effector_positions(tree: JointTree, frames: np.ndarray) -> np.ndarray:
    """World position of each effector [m], shape (E, 3), from :func:`joint_frames`."""
    if not tree.effectors:
        return np.zeros((0, 3))
    f = frames[tree.effector_joints]
    return np.einsum("eij,ej->ei", f[:, :3, :3], tree.effector_points) + f[:, :3, 3]


def joint_positions(frames: np.ndarray) -> np.ndarray:
    """World position of each joint's origin [m], shape (N, 3)."""
    return frames[:, :3, 3].copy()


def forward(tree: JointTree, pose: Pose | np.ndarray) -> dict[str, np.ndarray]:
    """World position [m] of every effector, by name."""
    points = effector_positions(tree, joint_frames(tree, pose))
    return {name: points[i] for i, name in enumerate(tree.effector_names)}
