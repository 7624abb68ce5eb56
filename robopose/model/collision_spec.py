"""What an arm's collision geometry is: shapes per link, the world around it, allowed pairs.

A *link* is the rigid body a joint moves, named after that joint; its frame is the joint's frame
after the joint's motion. The body the root joints sit on is the base link, named ``base``
(``base_link`` when a joint is itself called ``base``). Shapes are given in their link's frame
[m]. The world is in the base frame: a floor plane ``z = floor`` (``None``: no floor) and named
keep-out boxes. Queries on these types live in :mod:`robopose.collision`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from robopose.errors import ModelError, UnknownNameError
from robopose.model.joint import finite_vec3
from robopose.model.transforms import Vec3
from robopose.model.tree import JointTree

FLOOR = "floor"


def base_link_name(tree: JointTree) -> str:
    """The base link's name: ``base``, or ``base_link`` when a joint is called ``base``."""
    return "base_link" if "base" in tree else "base"


def _radius(value: float, owner: str) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ModelError(f"{owner}: radius must be a positive number [m], got {value!r}")
    return value


@dataclass(frozen=True)
class Sphere:
    """A ball of ``radius`` [m] around ``center`` [m] in its link's frame."""

    radius: float
    center: Vec3 = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _radius(self.radius, "sphere"))
        object.__setattr__(self, "center", finite_vec3(self.center, "center", "sphere", ""))


@dataclass(frozen=True)
class Capsule:
    """All points within ``radius`` [m] of the segment ``start``–``end`` [m] (link frame)."""

    radius: float
    start: Vec3
    end: Vec3

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _radius(self.radius, "capsule"))
        object.__setattr__(self, "start", finite_vec3(self.start, "start", "capsule", ""))
        object.__setattr__(self, "end", finite_vec3(self.end, "end", "capsule", ""))


@dataclass(frozen=True)
class Box:
    """A box of edge lengths ``size`` [m], centred at ``xyz`` [m] and turned by ``rpy`` [rad]."""

    size: Vec3
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        size = finite_vec3(self.size, "size", "box", "")
        if not all(v > 0 for v in size):
            raise ModelError(f"box: size must be 3 positive lengths [m], got {self.size!r}")
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "xyz", finite_vec3(self.xyz, "xyz", "box", ""))
        object.__setattr__(self, "rpy", finite_vec3(self.rpy, "rpy", "box", ""))


Shape = Sphere | Capsule | Box


@dataclass(frozen=True)
class KeepOut:
    """A named box in the world (a table edge, a wall, a camera) no link may enter."""

    name: str
    box: Box


@dataclass(frozen=True)
class AllowedPair:
    """Two bodies (links, ``floor`` or keep-out boxes) whose contact is not checked, and why."""

    first: str
    second: str
    reason: str = ""

    @property
    def key(self) -> frozenset[str]:
        return frozenset((self.first, self.second))


@dataclass(frozen=True)
class CollisionSpec:
    """An arm's collision geometry and world.

    A link without entries in ``shapes`` gets default capsules: one from its joint to each
    child joint and each effector on it (a sphere at its joint for a link with neither), of
    the radius in ``link_radii`` or else ``radius`` [m]. The base link gets capsules from the
    base origin to each root joint. ``floor`` is the floor's height [m] in the base frame.
    """

    radius: float = 0.02
    link_radii: tuple[tuple[str, float], ...] = ()
    shapes: tuple[tuple[str, tuple[Shape, ...]], ...] = ()
    floor: float | None = 0.0
    boxes: tuple[KeepOut, ...] = ()
    allowed: tuple[AllowedPair, ...] = ()
    # What the shapes only approximate (a URDF mesh checked as its bounding capsule, ...).
    warnings: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _radius(self.radius, "collision"))
        for link, r in self.link_radii:
            _radius(r, f"link {link!r}")
        if self.floor is not None and not math.isfinite(self.floor):
            raise ModelError(f"floor height must be finite, got {self.floor!r}")

    def link_names(self, tree: JointTree) -> tuple[str, ...]:
        """The base link's name, then every joint's link in tree order."""
        return (base_link_name(tree), *tree.names)

    def world_names(self) -> tuple[str, ...]:
        return ((FLOOR,) if self.floor is not None else ()) + tuple(b.name for b in self.boxes)

    def check(self, tree: JointTree) -> None:
        """Raise :class:`ModelError` for a name that is not a link or world body of ``tree``."""
        links = self.link_names(tree)
        for link, _ in (*self.link_radii, *self.shapes):
            if link not in links:
                raise UnknownNameError("link", link, links)
        seen = set(links)
        for box in self.boxes:
            if box.name in seen or box.name == FLOOR:
                raise ModelError(f"keep-out box {box.name!r}: the name is already a link or box")
            seen.add(box.name)
        bodies = (*links, *self.world_names())
        for pair in self.allowed:
            for name in (pair.first, pair.second):
                if name not in bodies:
                    raise UnknownNameError("link or world body", name, bodies)

    def remapped(self, old: JointTree, new: JointTree, renames: Mapping[str, str] | None = None
                 ) -> CollisionSpec:
        """This spec carried from tree ``old`` to ``new`` (a structure edit): links renamed
        by ``renames`` (old joint name → new), and the shapes, radii and allowed pairs of
        links ``new`` no longer has dropped."""
        names = {**dict(renames or {}), base_link_name(old): base_link_name(new)}
        links = set(self.link_names(new))
        bodies = links | set(self.world_names())

        def moved(name: str) -> str:
            return names.get(name, name)

        return replace(
            self,
            link_radii=tuple((moved(k), r) for k, r in self.link_radii if moved(k) in links),
            shapes=tuple((moved(k), v) for k, v in self.shapes if moved(k) in links),
            allowed=tuple(replace(p, first=moved(p.first), second=moved(p.second))
                          for p in self.allowed
                          if moved(p.first) in bodies and moved(p.second) in bodies),
        )
