"""What a solve asks of one effector: a point, and optionally a direction or a whole orientation."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointTree, Pose, joint_frames
from robopose.model.transforms import Mat3, Vec3, rpy_matrix

Quaternion = tuple[float, float, float, float]


class Aim(Enum):
    """How much of the effector's frame a :class:`Target` fixes."""

    POINT = "point"
    """The position only (3 DOF)."""
    DIRECTION = "direction"
    """The position and where the effector's axis points (5 DOF)."""
    ORIENTATION = "orientation"
    """The position and the effector frame's whole orientation (6 DOF)."""


class Part(Enum):
    """A part of a target a result may have missed."""

    POSITION = "position"
    ORIENTATION = "orientation"
    """The direction or the orientation."""


def _finite(values, count: int, what: str) -> tuple[float, ...]:
    if hasattr(values, "tolist"):
        values = values.tolist()
    try:
        out = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise ModelError(f"target {what} must be {count} numbers, got {values!r}") from None
    if len(out) != count or not all(math.isfinite(v) for v in out):
        raise ModelError(f"target {what} must be {count} finite numbers, got {values!r}")
    return out


def quaternion_matrix(q: Quaternion) -> Mat3:
    """The rotation (row-major 9-tuple) of a quaternion ``(x, y, z, w)`` (ROS order), normalised."""
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return (
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
    )  # fmt: skip


@dataclass(frozen=True)
class Target:
    """A target for one effector: ``position`` [m] in the world, and at most one of

    - ``direction``: the world direction the effector's axis (:attr:`Effector.direction`) should
      point along (normalised; "gripper down" is ``(0, 0, -1)``);
    - ``rpy`` [rad] (URDF roll, pitch, yaw) or ``quaternion`` ``(x, y, z, w)``: the world
      orientation of the effector's frame (:attr:`Effector.rotation`).

    ``weight`` weighs the squared distance [m²]; ``orientation_weight`` the squared angle, which
    the solver turns into a length with the tree's reach (an angle ``φ`` costs as much as a
    distance of ``2 sin(φ/2) × reach ≈ φ × reach``, see docs/solver.md). ``rotation`` is the
    orientation asked for as a row-major 9-tuple (None unless ``rpy`` or ``quaternion`` is given).
    """

    position: Vec3
    direction: Vec3 | None = None
    rpy: Vec3 | None = None
    quaternion: Quaternion | None = None
    weight: float = 1.0
    orientation_weight: float = 1.0
    rotation: Mat3 | None = field(init=False, default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        position = _finite(self.position, 3, "position")
        object.__setattr__(self, "position", position)
        given = [n for n in ("direction", "rpy", "quaternion") if getattr(self, n) is not None]
        if len(given) > 1:
            raise ModelError(f"a target takes one of direction, rpy or quaternion, got {' and '.join(given)}")
        for what in ("weight", "orientation_weight"):
            w = getattr(self, what)
            if isinstance(w, bool) or not isinstance(w, (int, float)) or not (math.isfinite(w) and w >= 0.0):
                raise ModelError(f"target {what} must be a finite number ≥ 0, got {w!r}")
            object.__setattr__(self, what, float(w))
        if self.direction is not None:
            x, y, z = _finite(self.direction, 3, "direction")
            n = math.sqrt(x * x + y * y + z * z)
            if n < 1e-12:
                raise ModelError(f"target direction must not be zero, got {self.direction!r}")
            object.__setattr__(self, "direction", (x / n, y / n, z / n))
        elif self.rpy is not None:
            rpy = _finite(self.rpy, 3, "rpy")
            object.__setattr__(self, "rpy", rpy)
            m = rpy_matrix(*rpy).reshape(9).tolist()
            object.__setattr__(self, "rotation", tuple(m))
        elif self.quaternion is not None:
            x, y, z, w = _finite(self.quaternion, 4, "quaternion")
            if x * x + y * y + z * z + w * w < 1e-12:
                raise ModelError(f"target quaternion must not be zero, got {self.quaternion!r}")
            object.__setattr__(self, "quaternion", (x, y, z, w))
            object.__setattr__(self, "rotation", quaternion_matrix((x, y, z, w)))

    @property
    def aim(self) -> Aim:
        """What the target fixes: the point, a direction as well, or a whole orientation."""
        if self.direction is not None:
            return Aim.DIRECTION
        return Aim.POINT if self.rotation is None else Aim.ORIENTATION


def target_at(tree: JointTree, pose: Pose, effector: str, aim: Aim = Aim.DIRECTION, *, weight: float = 1.0,
              orientation_weight: float = 1.0) -> Target:
    """The target ``effector`` meets in ``pose``: its position, and its axis direction
    (:attr:`Aim.DIRECTION`) or its frame's orientation (:attr:`Aim.ORIENTATION`) as a quaternion,
    with the given weights."""
    eff = tree.effector(effector)
    frame = joint_frames(tree, pose)[tree.index(eff.joint)]
    rot = frame[:3, :3]
    position = rot @ np.asarray(eff.point) + frame[:3, 3]
    if aim is Aim.POINT:
        return Target(position, weight=weight, orientation_weight=orientation_weight)
    if aim is Aim.DIRECTION:
        return Target(position, direction=rot @ np.asarray(eff.direction), weight=weight,
                      orientation_weight=orientation_weight)
    m = rot @ np.reshape(eff.rotation, (3, 3))
    return Target(position, quaternion=matrix_quaternion(m), weight=weight,
                  orientation_weight=orientation_weight)


def matrix_quaternion(m) -> Quaternion:
    """The quaternion ``(x, y, z, w)`` of a rotation matrix (3×3 array-like); ``w ≥ 0``."""
    r = np.asarray(m, dtype=float)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = ((r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4.0)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = (s / 4.0, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s)
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = ((r[0, 1] + r[1, 0]) / s, s / 4.0, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = ((r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4.0, (r[1, 0] - r[0, 1]) / s)
    x, y, z, w = (float(v) for v in q)
    return (-x, -y, -z, -w) if w < 0.0 else (x, y, z, w)
