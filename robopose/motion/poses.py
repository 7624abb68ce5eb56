"""Partial (masked) poses and the named pose library of an animation."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping

import numpy as np

from robopose.errors import ModelError, UnknownNameError
from robopose.model import JointTree, Pose


class PartialPose(Mapping[str, float]):
    """Values [rad or m] for some joints of a tree: a full pose, or a masked one.

    Names are kept in the tree's order, so two partial poses with the same values compare
    equal however they were built. Immutable. A follower (mimic joint) is never set: its value
    comes from its leader. A follower given with its leader (a full pose's values) is left out,
    the leader's value standing as in :meth:`JointTree.assign`; given without it, it is a
    :class:`ModelError` that names the leader.
    """

    __slots__ = ("_names", "_values")

    def __init__(self, tree: JointTree, values: Mapping[str, float]) -> None:
        for name in values:
            if name not in tree:
                raise UnknownNameError("joint", name, tree.names)
            leader = tree.leader_of(name)
            if leader is not None and leader not in values:
                raise ModelError(f"joint {name!r} follows {leader!r} (a mimic joint): it cannot be "
                                 f"keyed; key {leader!r} instead", name)
        names = tuple(n for n in tree.independent if n in values)
        out = []
        for n in names:
            v = float(values[n])
            if not math.isfinite(v):
                raise ModelError(f"joint {n!r}: pose value must be finite, got {values[n]!r}", n)
            out.append(v)
        self._names = names
        self._values = tuple(out)

    @classmethod
    def from_pose(cls, tree: JointTree, pose: Pose, joints: tuple[str, ...] | None = None) -> PartialPose:
        """The values of ``pose`` for ``joints`` (every independent joint by default).

        A follower among ``joints`` stands for its leader, which is what moves it.
        """
        q = tree.check_pose(pose)
        picked = tree.independent if joints is None else joints
        chosen = {tree.leader_of(n) or n for n in picked}
        return cls(tree, {n: float(q[tree.index(n)]) for n in tree.names if n in chosen})

    @property
    def names(self) -> tuple[str, ...]:
        """The joints this pose sets, in tree order."""
        return self._names

    def is_full(self, tree: JointTree) -> bool:
        """True when every independent joint of ``tree`` is set (followers never are)."""
        return self._names == tree.independent

    def over(self, base: Pose) -> Pose:
        """``base`` with this pose's joints set."""
        return base.replace(dict(zip(self._names, self._values)))

    def as_dict(self) -> dict[str, float]:
        return dict(zip(self._names, self._values))

    def __getitem__(self, name: str) -> float:
        try:
            return self._values[self._names.index(name)]
        except ValueError:
            raise UnknownNameError("joint in this pose", name, self._names) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, PartialPose):
            return self._names == other._names and self._values == other._values
        return NotImplemented

    def __hash__(self) -> int:
        return hash((self._names, self._values))

    def __repr__(self) -> str:
        body = ", ".join(f"{n}={v:.6g}" for n, v in zip(self._names, self._values))
        return f"PartialPose({body})"


class PoseLibrary(Mapping[str, PartialPose]):
    """Named poses of one arm (full or masked), in the order they were added. Immutable."""

    __slots__ = ("_poses", "_tree")

    def __init__(self, tree: JointTree,
                 poses: Mapping[str, PartialPose | Pose | Mapping[str, float]] | None = None) -> None:
        self._tree = tree
        out: dict[str, PartialPose] = {}
        for name, pose in dict(poses or {}).items():
            if not isinstance(name, str) or not name:
                raise ModelError(f"pose names must be non-empty strings, got {name!r}")
            out[name] = as_partial(tree, pose)
        self._poses = out

    @property
    def tree(self) -> JointTree:
        return self._tree

    def __getitem__(self, name: str) -> PartialPose:
        try:
            return self._poses[name]
        except KeyError:
            raise UnknownNameError("pose", name, self._poses) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._poses)

    def __len__(self) -> int:
        return len(self._poses)

    def with_pose(self, name: str, pose: PartialPose | Pose | Mapping[str, float]) -> PoseLibrary:
        """A library with ``name`` added, or replaced in place."""
        poses = dict(self._poses)
        poses[name] = as_partial(self._tree, pose)
        return PoseLibrary(self._tree, poses)

    def without(self, name: str) -> PoseLibrary:
        """A library without ``name`` (which must exist)."""
        self[name]
        return PoseLibrary(self._tree, {n: p for n, p in self._poses.items() if n != name})

    def renamed(self, old: str, new: str) -> PoseLibrary:
        """A library with pose ``old`` called ``new``, keeping its place in the order."""
        self[old]
        if new in self._poses and new != old:
            raise ModelError(f"a pose named {new!r} exists already", new)
        return PoseLibrary(self._tree, {(new if n == old else n): p for n, p in self._poses.items()})

    def __eq__(self, other: object) -> bool:
        if isinstance(other, PoseLibrary):
            return self._tree == other._tree and list(self._poses.items()) == list(other._poses.items())
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(self._poses.items()))

    def __repr__(self) -> str:
        return f"PoseLibrary({', '.join(self._poses)})"


def as_partial(tree: JointTree, pose: PartialPose | Pose | Mapping[str, float]) -> PartialPose:
    """``pose`` as a :class:`PartialPose` of ``tree`` (a full :class:`Pose` sets every joint)."""
    if isinstance(pose, Pose):
        return PartialPose.from_pose(tree, pose)
    if isinstance(pose, PartialPose):
        return PartialPose(tree, pose.as_dict())
    if isinstance(pose, np.ndarray):
        raise ModelError("give a pose as a Pose or a mapping of joint names to values")
    return PartialPose(tree, pose)
