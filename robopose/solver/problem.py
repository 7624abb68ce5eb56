"""One inverse-kinematics problem: which effectors go where (and which way), how much each counts,
what moves."""

from __future__ import annotations

import math
from collections.abc import Mapping

from robopose.errors import ModelError, UnknownNameError
from robopose.model import JointTree
from robopose.solver.kernel import FIXED, PRISMATIC, REVOLUTE, Kernel, Vec3
from robopose.solver.orientation import chord_angle, direction_terms, orientation_terms
from robopose.solver.target import Target

#: Target name tuples a kernel remembers the problem shape of (plain points, no weights given).
SHAPES = 64


class Problem:
    """Targets of one solve, flattened for the inner loops.

    The solver tracks a list ``e`` of **entries**: first each target's effector position [m]
    (``count`` of them, target ``k`` at entry ``k``), then the world vectors of the orientation
    terms (:mod:`robopose.solver.orientation`) of the targets that ask for a direction or an
    orientation. ``points[i]`` is entry ``i``'s goal (a point [m] or a unit direction) and
    ``weights[i]`` its weight, so the cost is ``Σ weights[i] |e[i] − points[i]|²`` over all
    entries; ``target_terms[k]`` are the entries of target ``k``'s terms and ``frames`` lists
    ``(k, entries, factors)`` for each target that has some. ``effectors[k]`` is target ``k``'s
    effector. ``angle_length`` [m/rad] turns the worst angle into the length :meth:`measure`
    compares with the position tolerance (the tolerance over the angle tolerance).

    Only independent joints (not mimic followers) that move and carry at least one live target
    (a positive position or orientation weight) in their subtree or their followers' subtrees
    are ``active``; ``reaches[n]`` lists the targets the ``n``-th active joint moves,
    ``turns[n]`` the term entries it turns (none for a prismatic joint, which turns nothing) and
    ``below[n]`` the joint indices of the active joints in its subtree. ``members[n]`` is
    ``((joint, multiplier, targets it carries), ...)`` over the active joint and its followers
    that carry targets, and ``coupled[n]`` says whether any follower is among them (then the
    joint's moves are worked out by :mod:`robopose.solver.coupled`); ``revolute[n]`` whether the
    joint turns (else it slides).
    """

    __slots__ = (
        "active", "anchors", "angle_length", "below", "count", "coupled", "effectors", "frames",
        "members", "names", "points", "reaches", "revolute", "roots", "target_terms", "turns", "vectors",
        "weights",
    )  # fmt: skip

    def __init__(
        self,
        tree: JointTree,
        kernel: Kernel,
        targets: Mapping[str, object],
        weights: Mapping[str, float] | None = None,
        angle_length: float = 1.0,
    ) -> None:
        self.angle_length = float(angle_length)
        if not weights:
            shape = kernel.shapes.get(tuple(targets))
            if shape is not None:  # plain points on effectors seen before: only the points are new
                plain: list[Vec3] = []
                for name, target in targets.items():
                    if isinstance(target, Target):
                        break
                    plain.append(_point(name, target))
                else:
                    self.points = tuple(plain)
                    (self.names, self.effectors, self.count, self.anchors, self.vectors, self.frames,
                     self.target_terms, self.weights, self.roots, self.active, self.reaches, self.turns,
                     self.below, self.members, self.coupled, self.revolute) = shape
                    return
        weights = weights or {}
        for name in weights:
            if name not in targets:
                raise UnknownNameError("target", name, tuple(targets))
        names: list[str] = []
        effs: list[int] = []
        points: list[Vec3] = []
        ws: list[float] = []
        framed: list[tuple[int, tuple[tuple[Vec3, Vec3, float], ...], float]] = []
        for name, target in targets.items():
            index = tree.effector_index(name)
            if isinstance(target, Target):
                point = target.position
                w = float(weights.get(name, target.weight))
                pairs = _terms(kernel, index, target)
                if pairs:
                    framed.append((len(names), pairs, target.orientation_weight))
            else:
                point = _point(name, target)
                w = float(weights.get(name, 1.0))
            if not (math.isfinite(w) and w >= 0.0):
                raise ModelError(f"weight of target {name!r} must be a finite number ≥ 0, got {w!r}", name)
            names.append(name)
            effs.append(index)
            points.append(point)
            ws.append(w)
        self.names = tuple(names)
        self.effectors = tuple(effs)
        self.count = len(names)
        self.anchors = tuple((kernel.effector_joint[e], kernel.effector_point[e]) for e in effs)
        terms: list[list[int]] = [[] for _ in names]
        vectors, frames = [], []
        scale = kernel.reach**2
        for k, pairs, ow in framed:
            entries = []
            for u, d, f in pairs:
                entries.append(len(points))
                vectors.append((kernel.effector_joint[effs[k]], u))
                points.append(d)
                ws.append(ow * f * scale)
            terms[k] = entries
            frames.append((k, tuple(entries), tuple(f for _, _, f in pairs)))
        self.vectors = tuple(vectors)
        self.frames = tuple(frames)
        self.target_terms = tuple(tuple(t) for t in terms)
        self.points = tuple(points)
        self.weights = tuple(ws)
        self.roots = tuple(math.sqrt(w) for w in ws)
        live = tuple(w > 0.0 for w in ws[: self.count])
        key = (self.effectors, live, tuple(len(t) for t in terms))
        layout = kernel.layouts.get(key)
        if layout is None:
            layout = kernel.layouts[key] = _layout(kernel, self.effectors, live, self.target_terms)
        self.active, self.reaches, self.turns, self.below, self.members, self.coupled, self.revolute = layout
        plain_points = not any(isinstance(t, Target) for t in targets.values())
        if not weights and plain_points and len(kernel.shapes) < SHAPES:
            kernel.shapes[self.names] = (
                self.names, self.effectors, self.count, self.anchors, self.vectors, self.frames,
                self.target_terms, self.weights, self.roots, *layout)

    def positions(self, kernel: Kernel, rots, pos) -> list[Vec3]:
        """The entries: each target's effector position [m], then each term's world vector."""
        if len(self.anchors) == 1 and not self.vectors:  # one point target, the commonest
            (j, (x, y, z)), = self.anchors
            r, t = rots[j], pos[j]
            return [(t[0] + r[0] * x + r[1] * y + r[2] * z, t[1] + r[3] * x + r[4] * y + r[5] * z,
                     t[2] + r[6] * x + r[7] * y + r[8] * z)]  # fmt: skip
        out = []
        for j, (x, y, z) in self.anchors:
            r, t = rots[j], pos[j]
            out.append((t[0] + r[0] * x + r[1] * y + r[2] * z, t[1] + r[3] * x + r[4] * y + r[5] * z,
                        t[2] + r[6] * x + r[7] * y + r[8] * z))  # fmt: skip
        for j, (x, y, z) in self.vectors:
            r = rots[j]
            out.append((r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z,
                        r[6] * x + r[7] * y + r[8] * z))  # fmt: skip
        return out

    def measure(self, positions: list[Vec3]) -> tuple[float, float]:
        """``(cost, worst)``: :meth:`cost` [m²] and :meth:`worst` [m] in one pass."""
        if len(positions) == 1:  # one point target: the loop below for one entry
            (x, y, z), = positions
            tx, ty, tz = self.points[0]
            w = self.weights[0]
            d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
            return w * d, math.sqrt(d) if w > 0.0 else 0.0
        total = out = 0.0
        if self.frames:
            count = self.count
            squares = []
            for i, ((x, y, z), (tx, ty, tz), w) in enumerate(zip(positions, self.points, self.weights)):
                d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
                squares.append(d)
                total += w * d
                if i < count and w > 0.0 and d > out:  # terms count in the cost, not as distances
                    out = d
            chord2 = 0.0  # the largest target's, as _worst_chord2 from the squares at hand
            for _, entries, factors in self.frames:
                c2 = 0.0
                for i, f in zip(entries, factors):
                    c2 += f * squares[i]
                if c2 > chord2:
                    chord2 = c2
            return total, max(math.sqrt(out), self.angle_length * chord_angle(chord2))
        for (x, y, z), (tx, ty, tz), w in zip(positions, self.points, self.weights):
            d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
            total += w * d
            if w > 0.0 and d > out:
                out = d
        return total, math.sqrt(out)

    def _worst_chord2(self, positions: list[Vec3]) -> float:
        """The largest squared chord ``Σ f |v − d|²`` of a target's terms (the angle grows with it)."""
        out = 0.0
        points = self.points
        for _, entries, factors in self.frames:
            chord2 = 0.0
            for i, f in zip(entries, factors):
                (x, y, z), (tx, ty, tz) = positions[i], points[i]
                chord2 += f * ((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
            if chord2 > out:
                out = chord2
        return out

    def cost(self, positions: list[Vec3]) -> float:
        """The weighted sum of squared distances [m²] over the entries (terms' angles as arcs)."""
        total = 0.0
        for (x, y, z), (tx, ty, tz), w in zip(positions, self.points, self.weights):
            total += w * ((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
        return total

    def worst(self, positions: list[Vec3]) -> float:
        """The largest distance [m] of a positively weighted target, or of its angle [rad] times
        ``angle_length`` when that is larger."""
        out = 0.0
        for (x, y, z), (tx, ty, tz), w in zip(positions[: self.count], self.points, self.weights):
            if w > 0.0:
                d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
                if d > out:
                    out = d
        out = math.sqrt(out)
        if self.frames:
            return max(out, self.angle_length * chord_angle(self._worst_chord2(positions)))
        return out

    def angles(self, positions: list[Vec3]) -> dict[int, float]:
        """Target index → its angle error [rad], for the targets asking for a direction or orientation."""
        out = {}
        points = self.points
        for k, entries, factors in self.frames:
            chord2 = 0.0
            for i, f in zip(entries, factors):
                (x, y, z), (tx, ty, tz) = positions[i], points[i]
                chord2 += f * ((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
            out[k] = chord_angle(chord2)
        return out

    def unreachable(self, kernel: Kernel) -> bool:
        """True when some target is certainly out of reach (beyond its chain's total length)."""
        for e, p, w in zip(self.effectors, self.points, self.weights):
            if w > 0.0 and math.hypot(*p) > kernel.chain_reach[e] * (1.0 + 1e-9):
                return True
        return False


def _layout(kernel: Kernel, effectors: tuple[int, ...], live: tuple[bool, ...],
            terms: tuple[tuple[int, ...], ...]):
    """The active joints, the targets and terms each moves and through which joints, for targets on
    ``effectors`` with positive position weights ``live`` and orientation term entries ``terms``."""

    def carried(j: int) -> tuple[int, ...]:
        end = kernel.subtree_end[j]
        joints = kernel.effector_joint
        return tuple(k for k, e in enumerate(effectors) if (live[k] or terms[k]) and j <= joints[e] < end)

    active, reaches, turns, members, coupled = [], [], [], [], []
    for j in range(kernel.n):
        if kernel.kind[j] == FIXED or not kernel.independent[j]:
            continue
        group = [(i, m, carried(i)) for i, m in ((j, 1.0), *kernel.followers[j])]
        group = [g for g in group if g[2]]
        if group:
            active.append(j)
            reach = tuple(sorted({k for _, _, mine in group for k in mine}))
            reaches.append(reach)
            turns.append(() if kernel.kind[j] == PRISMATIC else tuple(i for k in reach for i in terms[k]))
            members.append(tuple(group))
            coupled.append(any(i != j for i, _, _ in group))
    below = tuple(
        tuple(i for i in active if j < i < kernel.subtree_end[j]) for j in active
    )
    revolute = tuple(kernel.kind[j] == REVOLUTE for j in active)
    return tuple(active), tuple(reaches), tuple(turns), below, tuple(members), tuple(coupled), revolute


def _terms(kernel: Kernel, effector: int, target: Target) -> tuple[tuple[Vec3, Vec3, float], ...]:
    """The orientation terms of ``target`` on effector number ``effector`` (none without any)."""
    if target.orientation_weight <= 0.0:
        return ()
    if target.direction is not None:
        return direction_terms(kernel.effector_axis[effector], target.direction)
    if target.rotation is not None:
        return orientation_terms(kernel.effector_rotation[effector], target.rotation)
    return ()


def _point(name: str, value: object) -> Vec3:
    try:
        # numpy: one conversion instead of three scalar ones
        x, y, z = value.tolist() if hasattr(value, "tolist") else value  # type: ignore[misc]
        x, y, z = float(x), float(y), float(z)
    except (TypeError, ValueError):
        raise ModelError(f"target {name!r} must be 3 numbers [m], got {value!r}", name) from None
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ModelError(f"target {name!r} must be finite, got {value!r}", name)
    return (x, y, z)
