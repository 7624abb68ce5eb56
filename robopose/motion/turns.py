"""How an effector's direction or frame turns along a straight-line segment.

A :class:`Turn` says what of the effector's orientation the line holds to: nothing (``free``),
its axis (``direction``, 2 DOF: it turns from the first key's axis to the second's about their
common normal, a slerp) or its whole frame (``frame``, 3 DOF: the slerp of the two keys'
rotations). Either turns at a constant rate along the line: at the fraction ``s`` of the way,
the fraction ``s`` of the angle.
"""

from __future__ import annotations

import math
from enum import Enum

import numpy as np

from robopose.model.transforms import axis_angle_matrix


class Turn(Enum):
    """What a straight line holds the effector's orientation to."""

    FREE = "free"  # the point only; the orientation follows the joints
    DIRECTION = "direction"  # the effector's axis (2 DOF)
    FRAME = "frame"  # the effector's whole frame (3 DOF)


def rotation_vector(r: np.ndarray) -> np.ndarray:
    """The rotation vector (axis × angle [rad], angle in [0, π]) of the rotation matrix ``r``."""
    cos = min(1.0, max(-1.0, (float(np.trace(r)) - 1.0) / 2.0))
    angle = math.acos(cos)
    skew = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-6:
        return 0.5 * skew  # sin θ ≈ θ
    if math.pi - angle < 1e-6:  # a half turn: the axis from the symmetric part
        k = int(np.argmax(np.diag(r)))
        axis = (r[:, k] + np.eye(3)[k]) / math.sqrt(2.0 * (1.0 + r[k, k]))
        return angle * axis
    return angle / (2.0 * math.sin(angle)) * skew


def slerp_frames(r0: np.ndarray, r1: np.ndarray, s: float) -> np.ndarray:
    """The rotation at the fraction ``s`` of the way from ``r0`` to ``r1`` (world frames)."""
    v = rotation_vector(r0.T @ r1)
    angle = float(np.linalg.norm(v))
    if angle == 0.0:
        return np.array(r0, dtype=float)
    return r0 @ axis_angle_matrix(v / angle, s * angle)


def slerp_directions(d0: np.ndarray, d1: np.ndarray, s: float) -> np.ndarray:
    """The unit direction at the fraction ``s`` of the way from ``d0`` to ``d1``."""
    cos = min(1.0, max(-1.0, float(d0 @ d1)))
    angle = math.acos(cos)
    if angle < 1e-9:
        return np.array(d0, dtype=float)
    if math.pi - angle < 1e-9:  # opposite: any normal will do; the one nearest the x-z plane
        normal = np.cross(d0, (0.0, 1.0, 0.0) if abs(d0[1]) < 0.9 else (1.0, 0.0, 0.0))
        return axis_angle_matrix(normal / np.linalg.norm(normal), s * angle) @ d0
    return (math.sin((1 - s) * angle) * d0 + math.sin(s * angle) * d1) / math.sin(angle)


def direction_angle(a: np.ndarray, b: np.ndarray) -> float:
    """The angle [rad] between two unit directions."""
    return math.atan2(float(np.linalg.norm(np.cross(a, b))), float(a @ b))
