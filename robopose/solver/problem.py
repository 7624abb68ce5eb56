"""One inverse-kinematics problem: which effectors go where, how much each counts, what moves."""

from __future__ import annotations

import math
from collections.abc import Mapping

from robopose.errors import ModelError, UnknownNameError
from robopose.model import JointTree
from robopose.solver.kernel import FIXED, Kernel, Vec3


class Problem:
    """Targets of one solve, flattened for the inner loops.

    ``effectors[k]``, ``points[k]`` [m] and ``weights[k]`` describe target ``k``. Only independent
    joints (not mimic followers) that move and carry at least one targeted effector in their
    subtree or their followers' subtrees are ``active``; ``reaches[n]`` lists the targets the
    ``n``-th active joint moves and ``below[n]`` the joint indices of the active joints in its
    subtree. ``members[n]`` is ``((joint, multiplier, targets it carries), ...)`` over the active
    joint and its followers that carry targets, and ``coupled[n]`` says whether any follower is
    among them (then the joint's moves are worked out by :mod:`robopose.solver.coupled`).
    """

    __slots__ = (
        "active", "anchors", "below", "coupled", "effectors", "members", "names", "points", "reaches",
        "roots", "weights",
    )  # fmt: skip

    def __init__(
        self,
        tree: JointTree,
        kernel: Kernel,
        targets: Mapping[str, object],
        weights: Mapping[str, float] | None = None,
    ) -> None:
        weights = weights or {}
        for name in weights:
            if name not in targets:
                raise UnknownNameError("target", name, tuple(targets))
        names, effs, points, ws = [], [], [], []
        for name, target in targets.items():
            index = tree.effector_index(name)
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
        self.anchors = tuple((kernel.effector_joint[e], kernel.effector_point[e]) for e in effs)
        self.points = tuple(points)
        self.weights = tuple(ws)
        self.roots = tuple(math.sqrt(w) for w in ws)
        key = (self.effectors, tuple(w > 0.0 for w in ws))
        layout = kernel.layouts.get(key)
        if layout is None:
            layout = kernel.layouts[key] = _layout(kernel, self.effectors, ws)
        self.active, self.reaches, self.below, self.members, self.coupled = layout

    def positions(self, kernel: Kernel, rots, pos) -> list[Vec3]:
        """World position [m] of each target's effector, from :meth:`Kernel.frames`."""
        out = []
        for j, (x, y, z) in self.anchors:
            r, t = rots[j], pos[j]
            out.append((t[0] + r[0] * x + r[1] * y + r[2] * z, t[1] + r[3] * x + r[4] * y + r[5] * z,
                        t[2] + r[6] * x + r[7] * y + r[8] * z))  # fmt: skip
        return out

    def measure(self, positions: list[Vec3]) -> tuple[float, float]:
        """``(cost, worst)``: :meth:`cost` [m²] and :meth:`worst` [m] in one pass."""
        total = out = 0.0
        for (x, y, z), (tx, ty, tz), w in zip(positions, self.points, self.weights):
            d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
            total += w * d
            if w > 0.0 and d > out:
                out = d
        return total, math.sqrt(out)

    def cost(self, positions: list[Vec3]) -> float:
        """The weighted sum of squared distances to the targets [m²]."""
        total = 0.0
        for (x, y, z), (tx, ty, tz), w in zip(positions, self.points, self.weights):
            total += w * ((x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2)
        return total

    def worst(self, positions: list[Vec3]) -> float:
        """The largest distance [m] of a positively weighted target."""
        out = 0.0
        for (x, y, z), (tx, ty, tz), w in zip(positions, self.points, self.weights):
            if w > 0.0:
                d = (x - tx) ** 2 + (y - ty) ** 2 + (z - tz) ** 2
                if d > out:
                    out = d
        return math.sqrt(out)

    def unreachable(self, kernel: Kernel) -> bool:
        """True when some target is certainly out of reach (beyond its chain's total length)."""
        for e, p, w in zip(self.effectors, self.points, self.weights):
            if w > 0.0 and math.hypot(*p) > kernel.chain_reach[e] * (1.0 + 1e-9):
                return True
        return False


def _layout(kernel: Kernel, effectors: tuple[int, ...], weights: list[float]):
    """The active joints, the targets each moves and through which joints, for targets on ``effectors``."""

    def carried(j: int) -> tuple[int, ...]:
        end = kernel.subtree_end[j]
        return tuple(
            k for k, e in enumerate(effectors) if weights[k] > 0.0 and j <= kernel.effector_joint[e] < end
        )

    active, reaches, members, coupled = [], [], [], []
    for j in range(kernel.n):
        if kernel.kind[j] == FIXED or not kernel.independent[j]:
            continue
        group = [(i, m, carried(i)) for i, m in ((j, 1.0), *kernel.followers[j])]
        group = [g for g in group if g[2]]
        if group:
            active.append(j)
            reaches.append(tuple(sorted({k for _, _, mine in group for k in mine})))
            members.append(tuple(group))
            coupled.append(any(i != j for i, _, _ in group))
    below = tuple(
        tuple(i for i in active if j < i < kernel.subtree_end[j]) for j in active
    )
    return tuple(active), tuple(reaches), below, tuple(members), tuple(coupled)


def _point(name: str, value: object) -> Vec3:
    if hasattr(value, "tolist"):  # numpy: one conversion instead of three scalar ones
        value = value.tolist()
    try:
        x, y, z = (float(v) for v in value)  # type: ignore[attr-defined]  # checked at run time: TypeError
    except (TypeError, ValueError):
        raise ModelError(f"target {name!r} must be 3 numbers [m], got {value!r}", name) from None
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ModelError(f"target {name!r} must be finite, got {value!r}", name)
    return (x, y, z)
