"""Joints and effectors: the parts a :class:`~robopose.model.tree.JointTree` is made of."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from robopose.errors import ModelError
from robopose.model.transforms import Mat3, Vec3, rpy_matrix


class JointKind(str, Enum):
    """How a joint moves: about its axis, along it, or not at all."""

    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"
    FIXED = "fixed"

    @property
    def unit(self) -> str:
        """The unit of the joint's value: ``rad``, ``m`` or empty for fixed joints."""
        return {"revolute": "rad", "prismatic": "m", "fixed": ""}[self.value]


def finite_vec3(value, what: str, owner: str, subject: str) -> Vec3:
    """``value`` as 3 finite floats, or a :class:`ModelError` naming ``owner``'s ``what``."""
    try:
        x, y, z = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ModelError(f"{owner}: {what} must be 3 numbers, got {value!r}", subject) from None
    if not all(math.isfinite(v) for v in (x, y, z)):
        raise ModelError(f"{owner}: {what} must be finite, got {value!r}", subject)
    return (x, y, z)


@dataclass(frozen=True)
class Mimic:
    """A follower joint's rule: its value is ``multiplier × value of joint + offset``.

    URDF ``<mimic joint="" multiplier="" offset=""/>`` semantics: ``offset`` is in the
    follower's unit [rad or m], ``multiplier`` is a finite non-zero number (so the leader
    value that puts a follower at a given value always exists).
    """

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.joint, str) or not self.joint:
            raise ModelError(f"mimic: joint must be a joint name, got {self.joint!r}")
        for what in ("multiplier", "offset"):
            value = getattr(self, what)
            if isinstance(value, bool):
                raise ModelError(f"mimic of {self.joint!r}: {what} must be a number, got {value!r}")
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise ModelError(
                    f"mimic of {self.joint!r}: {what} must be a number, got {value!r}"
                ) from None
            if not math.isfinite(number):
                raise ModelError(f"mimic of {self.joint!r}: {what} must be finite, got {value!r}")
            object.__setattr__(self, what, number)
        if self.multiplier == 0.0:
            raise ModelError(f"mimic of {self.joint!r}: multiplier must not be 0")

    def value(self, leader: float) -> float:
        """The follower's value [rad or m] for the leader's value ``leader``."""
        return self.multiplier * leader + self.offset

    def leader(self, value: float) -> float:
        """The leader's value that puts the follower at ``value``."""
        return (value - self.offset) / self.multiplier

    def then(self, outer: Mimic) -> Mimic:
        """The rule of a joint that follows (by ``outer``) a joint following by this rule."""
        return Mimic(self.joint, outer.multiplier * self.multiplier,
                     outer.multiplier * self.offset + outer.offset)


@dataclass(frozen=True)
class Joint:
    """One joint of an arm.

    The joint's frame is its parent's frame moved by ``origin_xyz`` [m] and ``origin_rpy``
    [rad] (URDF convention), then by the joint's own motion: a rotation of ``q`` [rad] about
    ``axis`` (revolute) or a translation of ``q`` [m] along it (prismatic). ``parent`` is the
    name of the parent joint, or ``None`` for a joint attached to the base. ``lower``/``upper``
    are the limits of ``q``; a revolute joint may have infinite limits (continuous).
    ``mimic`` makes the joint a follower: its value is derived from another joint's, never
    chosen on its own (see :class:`Mimic`).
    """

    name: str
    parent: str | None = None
    kind: JointKind = JointKind.REVOLUTE
    axis: Vec3 = (0.0, 0.0, 1.0)
    origin_xyz: Vec3 = (0.0, 0.0, 0.0)
    origin_rpy: Vec3 = (0.0, 0.0, 0.0)
    lower: float = -math.pi
    upper: float = math.pi
    mimic: Mimic | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ModelError(f"joint name must be a non-empty string, got {self.name!r}")
        kind = JointKind(self.kind) if not isinstance(self.kind, JointKind) else self.kind
        object.__setattr__(self, "kind", kind)
        owner = f"joint {self.name!r}"
        axis = finite_vec3(self.axis, "axis", owner, self.name)
        norm = math.sqrt(sum(v * v for v in axis))
        if kind is not JointKind.FIXED and norm < 1e-12:
            raise ModelError(f"joint {self.name!r}: axis is the zero vector", self.name)
        if norm >= 1e-12:
            axis = (axis[0] / norm, axis[1] / norm, axis[2] / norm)
        object.__setattr__(self, "axis", axis)
        object.__setattr__(self, "origin_xyz", finite_vec3(self.origin_xyz, "origin xyz", owner, self.name))
        object.__setattr__(self, "origin_rpy", finite_vec3(self.origin_rpy, "origin rpy", owner, self.name))
        lower, upper = float(self.lower), float(self.upper)
        if kind is JointKind.FIXED:
            lower = upper = 0.0
        if math.isnan(lower) or math.isnan(upper):
            raise ModelError(f"joint {self.name!r}: limits must be numbers", self.name)
        if lower > upper:
            raise ModelError(
                f"joint {self.name!r}: lower limit {lower:g} is above upper limit {upper:g}",
                self.name,
            )
        if kind is JointKind.PRISMATIC and not (math.isfinite(lower) and math.isfinite(upper)):
            raise ModelError(f"joint {self.name!r}: a prismatic joint needs finite limits", self.name)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)
        if self.mimic is not None:
            if not isinstance(self.mimic, Mimic):
                raise ModelError(f"joint {self.name!r}: mimic must be a Mimic, got {self.mimic!r}",
                                 self.name)
            if kind is JointKind.FIXED:
                raise ModelError(f"joint {self.name!r}: a fixed joint cannot mimic another joint",
                                 self.name)
            if self.mimic.joint == self.name:
                raise ModelError(f"joint {self.name!r}: mimics itself", self.name)

    @property
    def movable(self) -> bool:
        """True for revolute and prismatic joints."""
        return self.kind is not JointKind.FIXED

    @property
    def continuous(self) -> bool:
        """True for a revolute joint without finite limits."""
        return self.kind is JointKind.REVOLUTE and not (
            math.isfinite(self.lower) and math.isfinite(self.upper)
        )


@dataclass(frozen=True)
class Effector:
    """A named point fixed in a joint's frame: ``point`` [m] in the frame of ``joint``.

    An effector may carry a frame too, for targets that ask for an orientation: ``rpy`` [rad]
    (URDF fixed-axis roll, pitch, yaw) turns the joint's frame into the effector's, and ``axis``
    is a unit direction in the joint's frame (a gripper's approach axis) that direction targets
    point. Without ``axis`` it is the effector frame's z axis; without ``rpy`` the effector's
    frame is its joint's. ``has_frame`` says whether either was given.
    """

    name: str
    joint: str
    point: Vec3 = field(default=(0.0, 0.0, 0.0))
    axis: Vec3 | None = None
    rpy: Vec3 | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ModelError(f"effector name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.joint, str) or not self.joint:
            raise ModelError(f"effector {self.name!r}: joint must be a joint name", self.name)
        owner = f"effector {self.name!r}"
        point = finite_vec3(self.point, "point", owner, self.name)
        object.__setattr__(self, "point", point)
        if self.rpy is not None:
            object.__setattr__(self, "rpy", finite_vec3(self.rpy, "rpy", owner, self.name))
        if self.axis is not None:
            x, y, z = finite_vec3(self.axis, "axis", owner, self.name)
            norm = math.sqrt(x * x + y * y + z * z)
            if norm < 1e-9:
                raise ModelError(f"{owner}: axis must not be zero, got {self.axis!r}", self.name)
            object.__setattr__(self, "axis", (x / norm, y / norm, z / norm))

    @property
    def has_frame(self) -> bool:
        """True when the effector was given an axis or an orientation."""
        return self.axis is not None or self.rpy is not None

    @property
    def rotation(self) -> Mat3:
        """The effector frame in its joint's frame (row-major 9-tuple; identity without ``rpy``)."""
        if self.rpy is None:
            return (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
        m = rpy_matrix(*self.rpy).reshape(9).tolist()
        return (m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])

    @property
    def direction(self) -> Vec3:
        """The unit axis direction targets point, in the joint's frame."""
        if self.axis is not None:
            return self.axis
        r = self.rotation
        return (r[2], r[5], r[8])
