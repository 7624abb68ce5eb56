"""Mimic joints: which joints follow which, by what rule, and the limits that follows from it.

A follower's value is ``multiplier × leader + offset`` (:class:`~robopose.model.joint.Mimic`).
A follower of a follower is resolved to the independent joint at the head of its chain, with
the rules composed, so every follower below is driven by exactly one independent joint.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robopose.errors import ModelError
from robopose.model.joint import Joint, Mimic


def _limits(lower: float, upper: float) -> str:
    return f"[{lower:g}, {upper:g}]"


def resolve(joints: Sequence[Joint]) -> dict[str, Mimic]:
    """Each follower's rule relative to the independent joint that drives it, by follower name.

    Raises :class:`ModelError` (naming the follower) for a leader that does not exist, does
    not move, or is of another kind than its follower, and for followers that follow each
    other in a cycle.
    """
    by_name = {j.name: j for j in joints}
    for joint in joints:
        rule = joint.mimic
        if rule is None:
            continue
        leader = by_name.get(rule.joint)
        if leader is None:
            raise ModelError(
                f"joint {joint.name!r}: mimics unknown joint {rule.joint!r}; "
                f"joints: {', '.join(by_name)}",
                joint.name,
            )
        if not leader.movable:
            raise ModelError(
                f"joint {joint.name!r}: mimics fixed joint {leader.name!r}; a leader must move",
                joint.name,
            )
        if leader.kind is not joint.kind:
            raise ModelError(
                f"joint {joint.name!r} ({joint.kind.value}) mimics {leader.name!r} "
                f"({leader.kind.value}): a follower and its leader must be of the same kind",
                joint.name,
            )
    resolved: dict[str, Mimic] = {}
    for joint in joints:
        if joint.mimic is None:
            continue
        rule, seen = joint.mimic, [joint.name]
        while True:
            leader = by_name[rule.joint]
            if leader.mimic is None:
                break
            if leader.name in seen:
                cycle = [*seen[seen.index(leader.name):], leader.name]
                raise ModelError(f"mimic joints form a cycle: {' -> '.join(cycle)}", joint.name)
            seen.append(leader.name)
            rule = leader.mimic.then(rule)
        resolved[joint.name] = rule
    return resolved


def _inward(bound: float, toward: float, rule: Mimic, lower: float, upper: float) -> float:
    """``bound`` moved by a few ulps toward ``toward`` until the follower lands in its limits.

    Mapping a follower's limit through the inverse rule can land one rounding step outside;
    nudging the leader's bound keeps every completed pose inside the follower's limits exactly.
    """
    for _ in range(64):
        if not math.isfinite(bound) or lower <= rule.value(bound) <= upper:
            return bound
        bound = math.nextafter(bound, toward)
    return bound


def leader_limits(rule: Mimic, lower: float, upper: float) -> tuple[float, float]:
    """The leader values [rad or m] that keep a follower with limits ``lower``..``upper`` inside."""
    a, b = rule.leader(lower), rule.leader(upper)
    if rule.multiplier < 0:
        a, b = b, a
    if a > b:
        return a, b
    return _inward(a, math.inf, rule, lower, upper), _inward(b, -math.inf, rule, lower, upper)


@dataclass(frozen=True)
class MimicMap:
    """The followers of a tree as index tuples in tree order, for filling q vectors fast."""

    followers: tuple[int, ...]
    leaders: tuple[int, ...]
    multipliers: tuple[float, ...]
    offsets: tuple[float, ...]

    @classmethod
    def build(cls, names: Sequence[str], rules: dict[str, Mimic]) -> MimicMap:
        index = {n: i for i, n in enumerate(names)}
        order = sorted(rules, key=index.__getitem__)
        return cls(
            tuple(index[n] for n in order),
            tuple(index[rules[n].joint] for n in order),
            tuple(rules[n].multiplier for n in order),
            tuple(rules[n].offset for n in order),
        )

    def complete(self, q: np.ndarray) -> np.ndarray:
        """A copy of ``q`` [rad or m] with every follower set from its leader.

        ``q`` is one pose (N,) or many (..., N): the last axis is the joints, in tree order.
        """
        out = np.array(q, dtype=float)
        if self.followers:
            out[..., list(self.followers)] = (
                np.asarray(self.multipliers) * out[..., list(self.leaders)] + np.asarray(self.offsets)
            )
        return out

    def complete_list(self, q: list[float]) -> list[float]:
        """The same as :meth:`complete` on a list of floats, in place (the solver's inner loops)."""
        for f, lead, m, o in zip(self.followers, self.leaders, self.multipliers, self.offsets):
            q[f] = m * q[lead] + o
        return q


def narrowed_limits(
    joints: Sequence[Joint], rules: dict[str, Mimic]
) -> tuple[np.ndarray, np.ndarray]:
    """Each joint's limits in force, in the order of ``joints``: a leader's narrowed by its followers'.

    Raises :class:`ModelError` naming the follower and its leader when no leader value keeps
    both within their limits.
    """
    index = {j.name: i for i, j in enumerate(joints)}
    lower = np.array([j.lower for j in joints], dtype=float)
    upper = np.array([j.upper for j in joints], dtype=float)
    for name, rule in rules.items():
        follower = joints[index[name]]
        lead = index[rule.joint]
        lo, hi = leader_limits(rule, follower.lower, follower.upper)
        new_lo, new_hi = max(lower[lead], lo), min(upper[lead], hi)
        if new_lo > new_hi:
            leader = joints[lead]
            raise ModelError(
                f"joint {name!r} {_limits(follower.lower, follower.upper)} mimics "
                f"{leader.name!r} {_limits(leader.lower, leader.upper)} by "
                f"{rule.multiplier:g} × {leader.name} + {rule.offset:g}: no value of "
                f"{leader.name!r} keeps both within their limits",
                name,
            )
        lower[lead], upper[lead] = new_lo, new_hi
    return lower, upper
