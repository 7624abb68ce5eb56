"""Orientation terms: a direction or an orientation target as pairs of unit vectors.

Every orientation part of a target becomes one or three **terms** ``(u, d, f)``: a unit vector
``u`` fixed in the effector's joint frame, the world direction ``d`` it should have, and a factor
``f``. A direction target is one term (the effector's axis, ``f = 1``); a whole orientation
``T`` is three, one per column of the effector frame ``E`` (``u = E e_i``, ``d = T e_i``,
``f = ½``). With ``v = R u`` the term's world vector for joint rotation ``R``, a target's
squared chord ``c² = Σ f |v − d|²`` equals ``4 sin²(φ/2)`` in both cases, ``φ`` the angle between
the effector's axis and ``d`` or of the rotation from the effector's frame to ``T``. The cost of a
term is ``w f L² |v − d|²``, ``w`` the target's orientation weight and ``L`` the tree's reach, so
an angle weighs as much as the arc of that radius. These are plain functions over tuples so the
batch solver can mirror them over arrays.
"""

from __future__ import annotations

import math

from robopose.model.transforms import Mat3, Vec3

#: Factor of each of the three axis terms of a whole orientation (so ``c²`` is ``4 sin²(φ/2)``).
ORIENTATION_FACTOR = 0.5


def direction_terms(axis: Vec3, direction: Vec3) -> tuple[tuple[Vec3, Vec3, float], ...]:
    """The one term of a direction target: the effector's ``axis`` (joint frame) along ``direction``."""
    return ((axis, direction, 1.0),)


def orientation_terms(effector: Mat3, goal: Mat3) -> tuple[tuple[Vec3, Vec3, float], ...]:
    """The three terms of an orientation target: each column of ``effector`` (the effector frame
    in its joint's frame) onto the same column of ``goal`` (the world orientation asked for)."""
    return tuple(
        ((effector[i], effector[3 + i], effector[6 + i]), (goal[i], goal[3 + i], goal[6 + i]),
         ORIENTATION_FACTOR)
        for i in range(3)
    )  # fmt: skip


def chord_angle(chord2: float) -> float:
    """The angle [rad] whose squared chord ``4 sin²(φ/2)`` is ``chord2``."""
    return 2.0 * math.asin(min(1.0, math.sqrt(max(chord2, 0.0)) / 2.0))


def rotation_angle(a: Mat3, b: Mat3) -> float:
    """The angle [rad] of the rotation between two orientations (row-major 9-tuples)."""
    trace = sum(a[i] * b[i] for i in range(9))  # tr(aᵀ b)
    return math.acos(min(1.0, max(-1.0, (trace - 1.0) / 2.0)))
