"""What the editor shows and solves about collisions: one checker per arm, one look per pose.

No pygame. :func:`checker_for` builds the arm's :class:`~robopose.collision.CollisionChecker`
once (an arm without a ``collision:`` section has none); :func:`look` answers, for one pose,
which links collide, where, and the smallest clearance with its pair. Both are cached, so a
frame that redraws an unchanged pose costs a dictionary look-up, not a query.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from robopose.collision import CollisionChecker, Contact
from robopose.model import Arm, Pose
from robopose.model.collision_spec import base_link_name
from robopose.solver.avoid import DEFAULT_MARGIN, CollisionAvoidance

#: Clearance [m] solved targets keep: the solver's own default. Pairs that no joint can bring
#: closer (the OpenMANIPULATOR-X's turntable 5 mm above the floor, its base 2.3 mm from joint2's
#: bracket) are allowed in the config by ``robopose collisions --suggest``, so they cannot make
#: every pose fall short of it.
AVOID_MARGIN = DEFAULT_MARGIN
_CHECKERS = 4  # arms kept (a structure edit makes a new one; undo brings an old one back)
_LOOKS = 8  # poses kept per process (the pose on screen, the drag's start, ghosts)


@dataclass(frozen=True)
class CollisionLook:
    """One pose's collisions: the colliding bodies (link names), a point per contact [m] in the
    base frame, and the smallest clearance [m] (< 0: overlap) with the pair it belongs to."""

    colliding: frozenset[str]
    points: tuple[tuple[float, float, float], ...]
    clearance: float
    pair: tuple[str, str] | None
    details: tuple[str, ...] = ()  # "gripper hits floor: ... overlap by 12.0 mm", deepest first

    @property
    def collides(self) -> bool:
        return bool(self.colliding)


_checkers: OrderedDict[int, tuple[Arm, CollisionChecker | None]] = OrderedDict()
_looks: OrderedDict[tuple[CollisionChecker, Pose], CollisionLook] = OrderedDict()


def checker_for(arm: Arm) -> CollisionChecker | None:
    """The collision checker of ``arm`` (built once and kept), or None without collision
    geometry."""
    key = id(arm)
    hit = _checkers.get(key)
    if hit is not None and hit[0] is arm:
        _checkers.move_to_end(key)
        return hit[1]
    checker = None if arm.collision is None else CollisionChecker(arm.tree, arm.collision)
    _checkers[key] = (arm, checker)  # the arm is kept too, so its id is not reused meanwhile
    while len(_checkers) > _CHECKERS:
        _checkers.popitem(last=False)
    return checker


def avoidance_for(arm: Arm, margin: float = AVOID_MARGIN) -> CollisionAvoidance | None:
    """What :func:`robopose.solver.solve` needs to keep ``margin`` [m], or None without
    collision geometry."""
    checker = checker_for(arm)
    return None if checker is None else CollisionAvoidance(checker, margin)


def look(arm: Arm, pose: Pose) -> CollisionLook | None:
    """The collisions of ``arm`` at ``pose`` (None without collision geometry), cached on the
    pose."""
    checker = checker_for(arm)
    if checker is None or not checker.pairs:
        return None
    key = (checker, pose)  # the checker itself (by identity), so a new one never hits
    hit = _looks.get(key)
    if hit is not None:
        _looks.move_to_end(key)
        return hit
    contacts = checker.contacts(np.asarray(pose.q, dtype=float))
    touching = [c for c in contacts if c.distance <= 0.0]
    nearest = contacts[0] if contacts else None
    links = {base_link_name(arm.tree), *arm.tree.names}
    points = tuple(_contact_point(c, links) for c in touching)
    out = CollisionLook(
        colliding=frozenset(n for c in touching for n in (c.first, c.second)),
        points=points,
        clearance=float(nearest.distance) if nearest else float("inf"),
        pair=(nearest.first, nearest.second) if nearest else None,
        details=tuple(f"{c.first} hits {c.second}: {c.describe()}" for c in touching),
    )
    _looks[key] = out
    while len(_looks) > _LOOKS:
        _looks.popitem(last=False)
    return out


def _contact_point(contact: Contact, links: set[str]) -> tuple[float, float, float]:
    """Where to mark a contact [m]: against a world body, the link's point deepest inside it
    (on the link drawn red, where the table top would cut it); between two links, midway
    between their closest points."""
    if contact.second not in links:
        return contact.point_first
    mid = 0.5 * (np.asarray(contact.point_first) + np.asarray(contact.point_second))
    return (float(mid[0]), float(mid[1]), float(mid[2]))


def clearance_text(found: CollisionLook | None) -> str | None:
    """The status bar's clearance: "clearance 12.3 mm (joint3–floor)", or the collision."""
    if found is None or found.pair is None:
        return None
    a, b = found.pair
    mm = found.clearance * 1000.0
    if found.collides:
        return f"COLLISION {a}–{b}: clearance {mm:+.1f} mm"
    return f"clearance {mm:.1f} mm ({a}–{b})"
