"""The limits and caps in force on a joint when followers (mimic joints) ride on it.

A follower's value is ``m × leader + o``, so its velocity and acceleration are ``|m|`` times
its leader's: a follower's cap ``c`` limits its leader to ``c / |m|``. Its position limits map
back through the rule (the tree narrows the leader's limits so, see
:meth:`~robopose.model.JointTree.limits`). Each bound says which follower sets it, so a
violation can name both joints.
"""

from __future__ import annotations

from dataclasses import dataclass

from robopose.model import Arm
from robopose.model.mimic import leader_limits


@dataclass(frozen=True)
class Bound:
    """A limit or cap [unit, unit/s or unit/s²]; ``via`` names the follower that sets it (None: the
    joint's own). ``value`` is None for a cap that is not configured."""

    value: float | None
    via: str | None = None


def _followers(arm: Arm, name: str):
    tree = arm.tree
    for follower in tree.followers:
        rule = tree.mimic(follower)
        if rule is not None and rule.joint == name:
            yield follower, rule


def position_limits(arm: Arm, name: str) -> tuple[Bound, Bound]:
    """The lower and upper limits in force on ``name`` [rad or m] and the follower setting each."""
    tree = arm.tree
    lower, upper = tree.limits(name)
    joint = tree.joint(name)
    low_via = high_via = None
    for follower, rule in _followers(arm, name):
        own = tree.joint(follower)
        lo, hi = leader_limits(rule, own.lower, own.upper)
        if lo == lower and lower != joint.lower:
            low_via = follower
        if hi == upper and upper != joint.upper:
            high_via = follower
    return Bound(lower, low_via), Bound(upper, high_via)


def caps(arm: Arm, name: str) -> tuple[Bound, Bound]:
    """The velocity and acceleration caps in force on ``name`` [unit/s, unit/s²].

    A leader's own servo caps, narrowed by each follower's servo caps divided by ``|m|``.
    """
    servo = arm.servo(name)
    velocity = Bound(servo.velocity_cap if servo is not None else None)
    acceleration = Bound(servo.max_acceleration if servo is not None else None)
    for follower, rule in _followers(arm, name):
        theirs = arm.servo(follower)
        if theirs is None:
            continue
        scale = abs(rule.multiplier)
        v, a = theirs.velocity_cap, theirs.max_acceleration
        if velocity.value is None or v / scale < velocity.value:
            velocity = Bound(v / scale, follower)
        if a is not None and (acceleration.value is None or a / scale < acceleration.value):
            acceleration = Bound(a / scale, follower)
    return velocity, acceleration
