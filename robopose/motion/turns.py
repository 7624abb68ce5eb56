"""How an effector's direction or frame turns along a straight-line segment.

A :class:`Turn` says what of the effector's orientation the line holds to: nothing (``free``),
its axis (``direction``, 2 DOF: it turns from the first key's axis to the second's about their
common normal, a slerp), its whole frame (``frame``, 3 DOF: the slerp of the two keys'
rotations), or its axis's angles to the arm's plane (``pitch``, :func:`pitch_directions`: the
plane through the base joint's axis and the point, which a base yaw turns with the point; what
a four-joint arm, a yaw and three pitch joints, can hold on any line). Each turns at a constant
rate along the line: at the fraction ``s`` of the way, the fraction ``s`` of the angle.
"""

from __future__ import annotations

import math
from enum import Enum

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointKind, JointTree
from robopose.model.kinematics import joint_frames
from robopose.model.transforms import axis_angle_matrix


class Turn(Enum):
    """What a straight line holds the effector's orientation to."""

    FREE = "free"  # the point only; the orientation follows the joints
    DIRECTION = "direction"  # the effector's axis (2 DOF)
    FRAME = "frame"  # the effector's whole frame (3 DOF)
    PITCH = "pitch"  # the axis's angles to the arm's plane, which turns with the point

    @property
    def held(self) -> Turn:
        """What the solver holds each sample to: a pitch is a direction per sample."""
        return Turn.DIRECTION if self is Turn.PITCH else self


def base_axis(tree: JointTree, effector: str) -> tuple[np.ndarray, np.ndarray]:
    """The world origin [m] and unit axis of the first joint from the root that moves
    ``effector``: the axis a ``pitch`` turn's plane holds. Raises :class:`ModelError` when that
    joint slides (a SCARA's lift first, say) or nothing moves the effector."""
    for name in tree.chain(tree.effector(effector).joint):
        i = tree.index(name)
        if tree.kinds[i] is JointKind.FIXED:
            continue
        if tree.kinds[i] is not JointKind.REVOLUTE:
            raise ModelError(f"turn: pitch needs {effector}'s chain to start with a joint that turns; "
                             f"its first moving joint, {name!r}, slides", subject=effector)
        frame = joint_frames(tree, tree.zero_pose().q)[i]  # only fixed joints above it: any pose
        return frame[:3, 3].copy(), frame[:3, :3] @ tree.axes[i]
    raise ModelError(f"turn: pitch needs a joint that moves {effector}; none does", subject=effector)


def _in_plane(point: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> np.ndarray | None:
    """The unit vector from the base axis to ``point``, square to the axis; None on the axis."""
    r = point - origin
    r = r - (r @ axis) * axis
    size = float(np.linalg.norm(r))
    return None if size < 1e-9 else r / size


def _plane_angles(direction: np.ndarray, radial: np.ndarray, axis: np.ndarray) -> tuple[float, float]:
    """``(pitch, lean)`` [rad]: ``direction``'s angle from ``radial`` towards ``axis`` within the
    arm's plane, and its angle out of that plane (towards ``axis × radial``)."""
    side = np.cross(axis, radial)
    lean = math.asin(min(1.0, max(-1.0, float(direction @ side))))
    return math.atan2(float(direction @ axis), float(direction @ radial)), lean


def pitch_directions(points: np.ndarray, origin: np.ndarray, axis: np.ndarray, start: tuple,
                     end: tuple, s: np.ndarray) -> np.ndarray:
    """Unit directions (K, 3) at ``points`` (K, 3) [m], the fractions ``s`` (K,) of the way.

    The arm's plane at a point holds the base joint's world ``axis`` (through ``origin`` [m])
    and the point. ``start`` and ``end`` are each key's ``(point, direction)``: the direction's
    pitch in its plane (the angle from the horizontal way out to the point, towards the axis)
    and its lean out of the plane turn from the first key's to the second's at the fraction
    ``s``, the pitch the short way round; each sample's direction is made in its own point's
    plane. A point on the base axis takes the plane of the sample before it.
    """
    (p0, d0), (p1, d1) = start, end
    d0, d1 = np.asarray(d0, dtype=float), np.asarray(d1, dtype=float)
    radial0, radial1 = _in_plane(p0, origin, axis), _in_plane(p1, origin, axis)
    if radial0 is None and radial1 is None:  # both ends on the axis: the plane of the first's direction
        radial0 = _in_plane(origin + d0, origin, axis)
        if radial0 is None:  # ... or, pointing along the axis, any plane
            side = np.cross(axis, (1.0, 0.0, 0.0) if abs(axis[0]) < 0.9 else (0.0, 1.0, 0.0))
            radial0 = side / np.linalg.norm(side)
    radial0 = radial1 if radial0 is None else radial0
    radial1 = radial0 if radial1 is None else radial1
    assert radial0 is not None and radial1 is not None
    pitch0, lean0 = _plane_angles(d0, radial0, axis)
    pitch1, lean1 = _plane_angles(d1, radial1, axis)
    turn = math.remainder(pitch1 - pitch0, 2.0 * math.pi)
    out = np.empty((len(points), 3))
    radial = radial0
    for k, (point, f) in enumerate(zip(points, s)):
        here = _in_plane(point, origin, axis)
        radial = radial if here is None else here
        pitch, lean = pitch0 + f * turn, lean0 + f * (lean1 - lean0)
        in_plane = math.cos(pitch) * radial + math.sin(pitch) * axis
        out[k] = math.cos(lean) * in_plane + math.sin(lean) * np.cross(axis, radial)
    return out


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
