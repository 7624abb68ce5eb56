"""Poses: joint values by name over a read-only array in tree order."""

from __future__ import annotations

import struct
from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING

import numpy as np

from robopose.errors import ModelError, UnknownNameError

if TYPE_CHECKING:
    from robopose.model.tree import JointTree


#: Packers of n doubles, by n, for :func:`_readonly`.
_PACKERS: dict[int, struct.Struct] = {}


def _readonly(values: list[float]) -> np.ndarray:
    """A read-only float array of ``values``: numpy over an immutable buffer, about half the cost
    of an array made and then locked."""
    n = len(values)
    packer = _PACKERS.get(n)
    if packer is None:
        packer = _PACKERS[n] = struct.Struct(f"{n}d")
    return np.frombuffer(packer.pack(*values))  # float64, numpy's default


class Pose(Mapping[str, float]):
    """Joint values [rad for revolute, m for prismatic] keyed by joint name.

    ``pose.q`` is a read-only float array in the tree's order; ``pose["elbow"]`` reads one
    value. A pose is immutable: :meth:`replace` and :meth:`clip` return new poses.

    A pose made with ``tree=`` (as every pose the tree makes is) keeps the tree's mimic
    joints consistent: its followers are filled from their leaders here and in every pose
    :meth:`replace` and :meth:`with_q` derive from it. ``tree`` does not take part in equality.
    """

    __slots__ = ("_index", "_names", "_q", "_tree")

    def __init__(self, names: tuple[str, ...], q, *, tree: JointTree | None = None) -> None:
        names = tuple(names)
        arr = np.array(q, dtype=float).reshape(-1)
        if tree is not None and not tree.followers:
            tree = None
        if tree is not None:
            if tree.names != names:
                raise ModelError("pose joint names do not match its tree's")
            arr = tree.complete(arr)
        if arr.shape != (len(names),):
            raise ModelError(f"pose has {arr.size} values for {len(names)} joints")
        if not np.all(np.isfinite(arr)):
            bad = [n for n, v in zip(names, arr) if not np.isfinite(v)]
            raise ModelError(f"pose values must be finite; not finite: {', '.join(bad)}")
        arr.setflags(write=False)
        self._names = names
        self._q = arr
        self._tree = tree
        self._index = {n: i for i, n in enumerate(names)}
        if len(self._index) != len(names):
            raise ModelError("pose joint names must be unique")

    @classmethod
    def trusted(cls, names: tuple[str, ...], values: list[float], index: dict[str, int],
                tree: JointTree | None = None) -> Pose:
        """A pose made without the checks of the constructor, for code that already guarantees
        them (the solver's results): ``values`` [rad or m] are finite, one per name, in tree
        order, followers already set; ``index`` maps each name to its position and is shared,
        never changed; ``tree`` is None or a tree with followers (as the constructor keeps it)."""
        pose = cls.__new__(cls)
        arr = _readonly(values)
        pose._names = names
        pose._q = arr
        pose._tree = tree
        pose._index = index
        return pose

    @property
    def names(self) -> tuple[str, ...]:
        return self._names

    @property
    def tree(self) -> JointTree | None:
        """The tree whose followers this pose keeps consistent (None for a tree without any)."""
        return self._tree

    @property
    def q(self) -> np.ndarray:
        """The values in tree order (read-only)."""
        return self._q

    def __getitem__(self, name: str) -> float:
        try:
            return float(self._q[self._index[name]])
        except KeyError:
            raise UnknownNameError("joint", name, self._names) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def replace(self, values: Mapping[str, float] | None = None, **named: float) -> Pose:
        """A copy with some joints set; unknown names raise :class:`UnknownNameError`.

        With a tree, a follower named without its leader moves its leader
        (:meth:`JointTree.assign`).
        """
        merged = {**(values or {}), **named}
        for name in merged:
            if name not in self._index:
                raise UnknownNameError("joint", name, self._names)
        if self._tree is not None:
            return Pose(self._names, self._tree.assign(self._q, merged), tree=self._tree)
        q = self._q.copy()
        for name, value in merged.items():
            q[self._index[name]] = float(value)
        return Pose(self._names, q)

    def with_q(self, q) -> Pose:
        """A pose over the same joints with all values replaced (followers completed)."""
        return Pose(self._names, q, tree=self._tree)

    def clip(self, tree: JointTree) -> Pose:
        """This pose with every value clipped into ``tree``'s limits in force, complete."""
        return Pose(self._names, tree.clip(tree.check_pose(self)), tree=tree)

    def as_dict(self) -> dict[str, float]:
        return {n: float(v) for n, v in zip(self._names, self._q)}

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Pose):
            return self._names == other._names and bool(np.array_equal(self._q, other._q))
        return NotImplemented

    def __hash__(self) -> int:
        return hash((self._names, self._q.tobytes()))

    def __repr__(self) -> str:
        body = ", ".join(f"{n}={v:.6g}" for n, v in zip(self._names, self._q))
        return f"Pose({body})"
