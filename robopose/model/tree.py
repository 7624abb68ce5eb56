"""The joint tree: an arm's kinematic structure, validated and stored in topological order."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import replace
from functools import cached_property

import numpy as np

from robopose.errors import ModelError, UnknownNameError
from robopose.model.joint import Effector, Joint, JointKind, Mimic
from robopose.model.mimic import MimicMap, narrowed_limits, resolve
from robopose.model.pose import Pose
from robopose.model.transforms import origin_transform


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


def _topological(joints: tuple[Joint, ...]) -> tuple[Joint, ...]:
    """Order joints so every parent comes before its children, keeping the given order otherwise."""
    by_name: dict[str, Joint] = {}
    for joint in joints:
        if joint.name in by_name:
            raise ModelError(f"duplicate joint name {joint.name!r}", joint.name)
        by_name[joint.name] = joint
    for joint in joints:
        if joint.parent is not None and joint.parent not in by_name:
            known = ", ".join(by_name)
            raise ModelError(
                f"joint {joint.name!r}: unknown parent {joint.parent!r}; joints: {known}",
                joint.name,
            )
    # Depth-first from the roots, in the given order, so a subtree's joints are contiguous.
    children: dict[str | None, list[Joint]] = {}
    for joint in joints:
        children.setdefault(joint.parent, []).append(joint)
    ordered: list[Joint] = []
    stack = list(reversed(children.get(None, [])))
    while stack:
        joint = stack.pop()
        ordered.append(joint)
        stack.extend(reversed(children.get(joint.name, [])))
    if len(ordered) < len(joints):  # joints not reachable from the base hang in a cycle
        reached = {j.name for j in ordered}
        cycle = [j.name for j in joints if j.name not in reached]
        raise ModelError(f"joints form a cycle: {' -> '.join(cycle)}", cycle[0])
    return tuple(ordered)


class JointTree:
    """An immutable tree (or forest) of joints with named effectors.

    Joints are kept in depth-first topological order: a joint's index is greater than its
    parent's, and the joints of a subtree are contiguous. Arrays exposed here are read-only.

    Followers (joints with a :class:`~robopose.model.joint.Mimic`) are derived from the
    independent joint that leads them: every pose the tree makes or checks has them filled in
    (:meth:`complete`), and a leader's limits in :attr:`lower`/:attr:`upper` are narrowed so
    that its followers stay inside theirs.
    """

    def __init__(self, joints: Iterable[Joint], effectors: Iterable[Effector] = ()) -> None:
        joints = tuple(joints)
        if not joints:
            raise ModelError("an arm needs at least one joint")
        self._joints = _topological(joints)
        self._index = {j.name: i for i, j in enumerate(self._joints)}
        effectors = tuple(effectors)
        seen: set[str] = set()
        for eff in effectors:
            if eff.name in seen:
                raise ModelError(f"duplicate effector name {eff.name!r}", eff.name)
            seen.add(eff.name)
            if eff.joint not in self._index:
                raise ModelError(
                    f"effector {eff.name!r}: unknown joint {eff.joint!r}; "
                    f"joints: {', '.join(self.names)}",
                    eff.name,
                )
        self._effectors = effectors
        self._effector_index = {e.name: i for i, e in enumerate(effectors)}
        self._rules = resolve(self._joints)
        self._mimic_map = MimicMap.build(self.names, self._rules)
        lower, upper = narrowed_limits(self._joints, self._rules)
        self._lower, self._upper = _readonly(lower), _readonly(upper)

    # -- structure -----------------------------------------------------------------------

    @property
    def joints(self) -> tuple[Joint, ...]:
        """All joints in topological order."""
        return self._joints

    @property
    def effectors(self) -> tuple[Effector, ...]:
        """All effectors, in the order given."""
        return self._effectors

    @cached_property
    def names(self) -> tuple[str, ...]:
        """Joint names in tree order (the order of :attr:`Pose.q`)."""
        return tuple(j.name for j in self._joints)

    @cached_property
    def effector_names(self) -> tuple[str, ...]:
        return tuple(e.name for e in self._effectors)

    def __len__(self) -> int:
        return len(self._joints)

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def index(self, name: str) -> int:
        """The position of joint ``name`` in tree order."""
        try:
            return self._index[name]
        except KeyError:
            raise UnknownNameError("joint", name, self.names) from None

    def joint(self, name: str) -> Joint:
        return self._joints[self.index(name)]

    def effector(self, name: str) -> Effector:
        try:
            return self._effectors[self._effector_index[name]]
        except KeyError:
            raise UnknownNameError("effector", name, self.effector_names) from None

    def effector_index(self, name: str) -> int:
        try:
            return self._effector_index[name]
        except KeyError:
            raise UnknownNameError("effector", name, self.effector_names) from None

    @cached_property
    def parent_indices(self) -> np.ndarray:
        """Index of each joint's parent, −1 for joints on the base."""
        return _readonly(
            np.array([-1 if j.parent is None else self._index[j.parent] for j in self._joints])
        )

    @cached_property
    def children(self) -> tuple[tuple[int, ...], ...]:
        """Indices of each joint's direct children."""
        out: list[list[int]] = [[] for _ in self._joints]
        for i, p in enumerate(self.parent_indices):
            if p >= 0:
                out[p].append(i)
        return tuple(tuple(c) for c in out)

    @cached_property
    def subtree_end(self) -> np.ndarray:
        """``subtree_end[i]``: one past the last index of joint i's subtree (they are contiguous)."""
        end = np.arange(1, len(self._joints) + 1)
        for i in range(len(self._joints) - 1, -1, -1):
            p = self.parent_indices[i]
            if p >= 0:
                end[p] = max(end[p], end[i])
        return _readonly(end)

    def subtree(self, name: str) -> tuple[str, ...]:
        """Names of joint ``name`` and every joint below it."""
        i = self.index(name)
        return self.names[i : self.subtree_end[i]]

    def is_ancestor(self, ancestor: int, joint: int) -> bool:
        """True when joint index ``joint`` lies in the subtree of ``ancestor`` (or is it)."""
        return ancestor <= joint < self.subtree_end[ancestor]

    def chain(self, name: str) -> tuple[str, ...]:
        """Joint names from the base down to ``name``."""
        i = self.index(name)
        out = []
        while i >= 0:
            out.append(self.names[i])
            i = int(self.parent_indices[i])
        return tuple(reversed(out))

    # -- arrays used by kinematics and solvers ---------------------------------------------

    @cached_property
    def kinds(self) -> tuple[JointKind, ...]:
        return tuple(j.kind for j in self._joints)

    @cached_property
    def origins(self) -> np.ndarray:
        """Fixed transform of each joint in its parent's frame, shape (N, 4, 4)."""
        return _readonly(np.array([origin_transform(j.origin_xyz, j.origin_rpy) for j in self._joints]))

    @cached_property
    def axes(self) -> np.ndarray:
        """Unit axis of each joint in its own frame, shape (N, 3)."""
        return _readonly(np.array([j.axis for j in self._joints], dtype=float))

    @property
    def lower(self) -> np.ndarray:
        """Lower limits in force [rad or m], shape (N,); −inf for continuous joints.

        A leader's are narrowed by its followers' (see :meth:`limits`).
        """
        return self._lower

    @property
    def upper(self) -> np.ndarray:
        """Upper limits in force [rad or m], shape (N,); +inf for continuous joints."""
        return self._upper

    def limits(self, name: str) -> tuple[float, float]:
        """The limits in force of joint ``name`` [rad or m].

        For a leader: its own limits intersected with each follower's mapped back through the
        follower's rule (a negative multiplier swaps them); for any other joint, its own.
        """
        i = self.index(name)
        return float(self._lower[i]), float(self._upper[i])

    # -- mimic joints ----------------------------------------------------------------------

    @cached_property
    def followers(self) -> tuple[str, ...]:
        """Names of the joints that mimic another joint, in tree order."""
        return tuple(self.names[i] for i in self._mimic_map.followers)

    @cached_property
    def independent(self) -> tuple[str, ...]:
        """Names of the joints whose values are chosen (every joint but the followers), in tree order."""
        return tuple(n for n in self.names if n not in self._rules)

    @property
    def mimic_map(self) -> MimicMap:
        """Follower and leader indices with their rules, for code that fills q vectors itself."""
        return self._mimic_map

    def mimic(self, name: str) -> Mimic | None:
        """Follower ``name``'s rule relative to the independent joint that drives it; None otherwise.

        Chains are resolved: a follower of a follower gets the multipliers multiplied.
        """
        self.index(name)
        return self._rules.get(name)

    def leader_of(self, name: str) -> str | None:
        """The independent joint that drives follower ``name``; None for an independent joint."""
        rule = self.mimic(name)
        return None if rule is None else rule.joint

    def leader_value(self, name: str, value: float) -> float:
        """The value [rad or m] of ``leader_of(name)`` that puts follower ``name`` at ``value``.

        This is what dragging a follower in the editor moves; :meth:`move_joint` does it on a pose.
        """
        rule = self.mimic(name)
        if rule is None:
            raise ModelError(f"joint {name!r} is not a follower: it has no leader", name)
        return rule.leader(float(value))

    def complete(self, q: np.ndarray) -> np.ndarray:
        """A copy of ``q`` [rad or m] (tree order) with every follower set from its leader."""
        return self._mimic_map.complete(q)

    def move_joint(self, pose: Pose, name: str, value: float) -> Pose:
        """``pose`` with joint ``name`` moved to ``value`` [rad or m] as far as the limits allow.

        A follower gets there by moving its leader (and so the leader's other followers); the
        result is clipped into the limits in force and complete.
        """
        q = np.array(self.check_pose(pose), dtype=float)
        rule = self.mimic(name)
        if rule is None:
            q[self.index(name)] = float(value)
        else:
            q[self.index(rule.joint)] = rule.leader(float(value))
        return Pose(self.names, self.clip(q), tree=self)

    def assign(self, q: np.ndarray, values: Mapping[str, float]) -> np.ndarray:
        """A copy of ``q`` with the named joints set, then completed.

        A follower named without its leader moves the leader to match it (the last such
        follower wins); when its leader is named too, the leader's value stands.
        """
        out = np.array(q, dtype=float)
        for name, value in values.items():
            out[self.index(name)] = float(value)
        for name, value in values.items():
            rule = self._rules.get(name)
            if rule is not None and rule.joint not in values:
                out[self._index[rule.joint]] = rule.leader(float(value))
        return self._mimic_map.complete(out)

    @cached_property
    def effector_joints(self) -> np.ndarray:
        """Joint index of each effector, shape (E,)."""
        return _readonly(np.array([self._index[e.joint] for e in self._effectors], dtype=int))

    @cached_property
    def effector_points(self) -> np.ndarray:
        """Each effector's point in its joint's frame [m], shape (E, 3)."""
        return _readonly(np.array([e.point for e in self._effectors], dtype=float).reshape(-1, 3))

    @cached_property
    def reach(self) -> float:
        """An upper bound of the distance from the base to any effector [m].

        The sum of the origin offsets along each effector's chain plus its point, with the
        prismatic travel added; used to scale tolerances.
        """
        best = 0.0
        for eff in self._effectors:
            total = float(np.linalg.norm(eff.point))
            for name in self.chain(eff.joint):
                joint = self.joint(name)
                total += float(np.linalg.norm(joint.origin_xyz))
                if joint.kind is JointKind.PRISMATIC:
                    total += max(abs(joint.lower), abs(joint.upper))
            best = max(best, total)
        return best

    # -- poses -----------------------------------------------------------------------------

    def clip(self, q: np.ndarray) -> np.ndarray:
        """``q`` clipped into the limits in force, followers then completed (a new array)."""
        clipped = np.clip(np.asarray(q, dtype=float), self._lower, self._upper)
        return self._mimic_map.complete(clipped) if self._rules else clipped

    def zero_pose(self) -> Pose:
        """Every joint at 0, or at its nearest limit where 0 is outside the limits.

        Followers sit where their leaders put them.
        """
        return Pose(self.names, self.clip(np.zeros(len(self))), tree=self)

    def pose(self, values: Mapping[str, float] | None = None, **named: float) -> Pose:
        """A pose from joint values by name; joints not given are at their zero-pose value.

        A follower given without its leader moves its leader (see :meth:`assign`).
        """
        return self.zero_pose().replace(values, **named)

    def within_limits(self, pose: Pose, tol: float = 1e-9) -> bool:
        """True when every joint of ``pose`` is inside its limits (with ``tol`` slack)."""
        q = self.check_pose(pose)
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def check_pose(self, pose: Pose | np.ndarray) -> np.ndarray:
        """The value array of ``pose``, after checking it belongs to this tree.

        Followers are set from their leaders (a new array when the tree has followers), so
        kinematics never sees a follower that disagrees with its leader.
        """
        if isinstance(pose, Pose):
            if pose.names != self.names:
                missing = [n for n in self.names if n not in pose.names]
                extra = [n for n in pose.names if n not in self._index]
                raise ModelError(
                    "pose does not match the tree"
                    + (f"; missing joints: {', '.join(missing)}" if missing else "")
                    + (f"; unknown joints: {', '.join(extra)}" if extra else "")
                )
            if not self._rules or pose.tree is self:
                return pose.q
            return self._mimic_map.complete(pose.q)
        q = np.asarray(pose, dtype=float)
        if q.shape != (len(self),):
            raise ModelError(f"pose has {q.size} values, the tree has {len(self)} joints")
        return self._mimic_map.complete(q) if self._rules else q

    # -- edits (used by the structure editor) ----------------------------------------------

    def replace_joint(self, name: str, /, **changes) -> JointTree:
        """A new tree with joint ``name`` changed; renaming also renames children, effectors and
        the followers' leader."""
        old = self.joint(name)
        new = replace(old, **changes)
        joints = []
        for j in self._joints:
            if j.name == name:
                j = new
            elif j.parent == name and new.name != name:
                j = replace(j, parent=new.name)
            if j.mimic is not None and j.mimic.joint == name and new.name != name:
                j = replace(j, mimic=replace(j.mimic, joint=new.name))
            joints.append(j)
        effectors = [
            replace(e, joint=new.name) if e.joint == name else e for e in self._effectors
        ]
        return JointTree(joints, effectors)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, JointTree):
            return NotImplemented
        return self._joints == other._joints and self._effectors == other._effectors

    def __hash__(self) -> int:
        return hash((self._joints, self._effectors))

    def __repr__(self) -> str:
        joints, effectors = ", ".join(self.names), ", ".join(self.effector_names)
        return f"JointTree({len(self)} joints: {joints}; effectors: {effectors})"

