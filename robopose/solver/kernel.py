"""A flat, float-only copy of a :class:`~robopose.model.JointTree` for the solver's inner loops.

Small numpy arrays cost about a microsecond per operation, which dominates a solver that touches
four to ten joints per iteration. The kernel therefore keeps every constant as plain Python
floats in tuples and evaluates forward kinematics with unrolled 3×3 arithmetic. Rotations are
row-major 9-tuples, vectors 3-tuples; lengths are in [m], angles in [rad].
"""

from __future__ import annotations

import math
import weakref

from robopose.model import JointKind, JointTree
from robopose.model.transforms import Mat3, Vec3, mat3_apply, mat3_mul

FIXED, REVOLUTE, PRISMATIC = 0, 1, 2
_KIND_CODE = {JointKind.FIXED: FIXED, JointKind.REVOLUTE: REVOLUTE, JointKind.PRISMATIC: PRISMATIC}



#: Poses whose frames a kernel keeps for :meth:`Kernel.frames_of`.
RECENT_POSES = 4

_IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


def _axial(r0: Mat3, axis: Vec3) -> tuple[int, float] | None:
    """``(column, sign)`` when ``r0`` is the identity and ``axis`` is ``sign`` × a coordinate axis."""
    if r0 != _IDENTITY:
        return None
    for column in range(3):
        if abs(axis[column]) == 1.0:
            return column, axis[column]
    return None


class Kernel:
    """Per-tree constants of the solver, built once per :class:`JointTree` (see :func:`kernel_for`).

    For a revolute joint with fixed rotation ``R0`` and unit axis ``a`` the local rotation
    ``R0·Rot(a, q)`` equals ``K + cos q·D + sin q·S`` with ``K = (R0 a) aᵀ``, ``D = R0 − K`` and
    ``S = R0 [a]×`` (Rodrigues), so a joint costs one 9-term blend and one 3×3 product. The
    common case of no fixed rotation and an axis along ±x, ±y or ±z (``axial``) only mixes two
    columns of the parent's rotation.

    Mimic joints: ``followers[j]`` lists ``(follower index, multiplier)`` for each follower of
    independent joint ``j``; :meth:`complete` fills followers into a value list. ``lower`` and
    ``upper`` are the tree's limits in force (a leader's narrowed by its followers').
    """

    __slots__ = (
        "axial", "chain_reach", "consts", "effector_axis", "effector_joint", "effector_point",
        "effector_rotation", "followers", "independent", "kind", "layouts", "lower", "mimic", "n",
        "name_index", "names", "packed", "packed_layouts", "packed_shapes", "parent", "reach", "recent",
        "shapes", "subtree_end", "upper", "wrap_kind",
    )  # fmt: skip

    def __init__(self, tree: JointTree) -> None:
        self.n = len(tree)
        self.kind = tuple(_KIND_CODE[k] for k in tree.kinds)
        self.parent = tuple(int(p) for p in tree.parent_indices)
        self.subtree_end = tuple(int(e) for e in tree.subtree_end)
        self.lower = tuple(float(v) for v in tree.lower)
        self.upper = tuple(float(v) for v in tree.upper)
        self.mimic = tree.mimic_map
        # what the results' poses share (Pose.trusted); no reference to the tree, which would keep
        # it alive in the cache of kernel_for
        self.names = tree.names
        self.name_index = {name: i for i, name in enumerate(tree.names)}
        follower_set = set(self.mimic.followers)
        self.independent = tuple(i not in follower_set for i in range(self.n))
        followers: list[list[tuple[int, float]]] = [[] for _ in range(self.n)]
        for f, lead, m in zip(self.mimic.followers, self.mimic.leaders, self.mimic.multipliers):
            followers[lead].append((f, m))
        self.followers = tuple(tuple(f) for f in followers)
        # the kind the polish's whole-turn wrap sees: a leader with followers never wraps, since
        # its followers would turn by their multiple of the turn
        self.wrap_kind = tuple(FIXED if followers[i] else k for i, k in enumerate(self.kind))
        # Per joint (K, D, S, origin, world axis) for a revolute joint; (R0, R0, R0, origin, world
        # axis) otherwise, so every entry has one shape.
        consts: list[tuple[Mat3, Mat3, Mat3, Vec3, Vec3]] = []
        axial: list[tuple[int, float] | None] = []
        for i in range(self.n):
            o = tree.origins[i]
            m = o[:3, :3].reshape(9).tolist()
            r0: Mat3 = (m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])
            t0 = (float(o[0, 3]), float(o[1, 3]), float(o[2, 3]))
            ax, ay, az = (float(v) for v in tree.axes[i])
            u = mat3_apply(r0, (ax, ay, az))
            axial.append(_axial(r0, (ax, ay, az)) if self.kind[i] == REVOLUTE else None)
            if self.kind[i] == REVOLUTE:
                k = (u[0] * ax, u[0] * ay, u[0] * az, u[1] * ax, u[1] * ay, u[1] * az,
                     u[2] * ax, u[2] * ay, u[2] * az)  # fmt: skip
                d = (r0[0] - k[0], r0[1] - k[1], r0[2] - k[2], r0[3] - k[3], r0[4] - k[4],
                     r0[5] - k[5], r0[6] - k[6], r0[7] - k[7], r0[8] - k[8])  # fmt: skip
                s = mat3_mul(r0, (0.0, -az, ay, az, 0.0, -ax, -ay, ax, 0.0))
                consts.append((k, d, s, t0, u))
            else:
                consts.append((r0, r0, r0, t0, u))
        self.consts = tuple(consts)
        self.axial = tuple(axial)
        self.effector_joint = tuple(int(j) for j in tree.effector_joints)
        self.effector_point: tuple[Vec3, ...] = tuple(
            (float(p[0]), float(p[1]), float(p[2])) for p in tree.effector_points)
        # each effector's frame and axis in its joint's frame, for orientation targets
        self.effector_rotation: tuple[Mat3, ...] = tuple(e.rotation for e in tree.effectors)
        self.effector_axis: tuple[Vec3, ...] = tuple(e.direction for e in tree.effectors)
        self.reach = float(tree.reach)
        self.chain_reach = tuple(self._chain_reach(e) for e in range(len(self.effector_joint)))
        # see problem.py: (effectors, live positions, terms per target) → layout
        self.layouts: dict[tuple[tuple[int, ...], tuple[bool, ...], tuple[int, ...]], tuple] = {}
        # see problem.py: target names → everything a problem of plain points holds but the points
        self.shapes: dict[tuple[str, ...], tuple] = {}
        # the frames of the last few poses solved from or to (a drag starts where the last ended)
        self.recent: dict[tuple[float, ...], tuple[list[Mat3], list[Vec3], list[Vec3]]] = {}
        # the compiled solver's arrays of this kernel and of its layouts (solver/compiled/pack.py)
        self.packed: tuple | None = None
        self.packed_layouts: dict[int, tuple] = {}
        self.packed_shapes: dict[tuple[str, ...], tuple] = {}

    def complete(self, q: list[float]) -> list[float]:
        """``q`` with every follower set from its leader, in place [rad or m]; returns ``q``."""
        return self.mimic.complete_list(q) if self.mimic.followers else q

    def _chain_reach(self, effector: int) -> float:
        """An upper bound of the effector's distance from the world origin [m]."""
        total = math.hypot(*self.effector_point[effector])
        i = self.effector_joint[effector]
        while i >= 0:
            total += math.hypot(*self.consts[i][3])
            if self.kind[i] == PRISMATIC:
                total += max(abs(self.lower[i]), abs(self.upper[i]))
            i = self.parent[i]
        return total

    def frames(self, q) -> tuple[list[Mat3], list[Vec3], list[Vec3]]:
        """World rotation, origin [m] and unit axis of every joint frame for joint values ``q``."""
        cos, sin = math.cos, math.sin
        n = self.n
        rots: list = [None] * n
        pos: list = [None] * n
        axes: list = [None] * n
        kind, parent, consts = self.kind, self.parent, self.consts
        for i, aligned in enumerate(self.axial):
            c = consts[i]
            if aligned is not None:
                p = parent[i]
                if p < 0:
                    a0, a1, a2, a3, a4, a5, a6, a7, a8 = _IDENTITY
                    tp = (0.0, 0.0, 0.0)
                else:
                    a0, a1, a2, a3, a4, a5, a6, a7, a8 = rots[p]
                    tp = pos[p]
                x, y, z = c[3]
                pos[i] = (tp[0] + a0 * x + a1 * y + a2 * z, tp[1] + a3 * x + a4 * y + a5 * z,
                          tp[2] + a6 * x + a7 * y + a8 * z)  # fmt: skip
                column, sign = aligned
                cq, sq = cos(q[i]), sign * sin(q[i])
                if column == 2:
                    rots[i] = (cq * a0 + sq * a1, cq * a1 - sq * a0, a2, cq * a3 + sq * a4, cq * a4 - sq * a3,
                               a5, cq * a6 + sq * a7, cq * a7 - sq * a6, a8)  # fmt: skip
                    axes[i] = (sign * a2, sign * a5, sign * a8)
                elif column == 1:
                    rots[i] = (cq * a0 - sq * a2, a1, sq * a0 + cq * a2, cq * a3 - sq * a5, a4,
                               sq * a3 + cq * a5, cq * a6 - sq * a8, a7, sq * a6 + cq * a8)  # fmt: skip
                    axes[i] = (sign * a1, sign * a4, sign * a7)
                else:
                    rots[i] = (a0, cq * a1 + sq * a2, cq * a2 - sq * a1, a3, cq * a4 + sq * a5,
                               cq * a5 - sq * a4, a6, cq * a7 + sq * a8, cq * a8 - sq * a7)  # fmt: skip
                    axes[i] = (sign * a0, sign * a3, sign * a6)
                continue
            if kind[i] == REVOLUTE:
                k, d, s, t, u = c
                cq, sq = cos(q[i]), sin(q[i])
                local = (
                    k[0] + cq * d[0] + sq * s[0], k[1] + cq * d[1] + sq * s[1], k[2] + cq * d[2] + sq * s[2],
                    k[3] + cq * d[3] + sq * s[3], k[4] + cq * d[4] + sq * s[4], k[5] + cq * d[5] + sq * s[5],
                    k[6] + cq * d[6] + sq * s[6], k[7] + cq * d[7] + sq * s[7], k[8] + cq * d[8] + sq * s[8],
                )  # fmt: skip
            else:
                local, _, _, t, u = c
                if kind[i] == PRISMATIC:
                    v = q[i]
                    t = (t[0] + u[0] * v, t[1] + u[1] * v, t[2] + u[2] * v)
            p = parent[i]
            if p < 0:
                rots[i], pos[i], axes[i] = local, t, u
                continue
            # inlined 3×3 products: this loop is the solver's hottest code
            a0, a1, a2, a3, a4, a5, a6, a7, a8 = rots[p]
            b0, b1, b2, b3, b4, b5, b6, b7, b8 = local
            rots[i] = (
                a0 * b0 + a1 * b3 + a2 * b6, a0 * b1 + a1 * b4 + a2 * b7, a0 * b2 + a1 * b5 + a2 * b8,
                a3 * b0 + a4 * b3 + a5 * b6, a3 * b1 + a4 * b4 + a5 * b7, a3 * b2 + a4 * b5 + a5 * b8,
                a6 * b0 + a7 * b3 + a8 * b6, a6 * b1 + a7 * b4 + a8 * b7, a6 * b2 + a7 * b5 + a8 * b8,
            )  # fmt: skip
            x, y, z = t
            tp = pos[p]
            pos[i] = (tp[0] + a0 * x + a1 * y + a2 * z, tp[1] + a3 * x + a4 * y + a5 * z,
                      tp[2] + a6 * x + a7 * y + a8 * z)  # fmt: skip
            x, y, z = u
            axes[i] = (a0 * x + a1 * y + a2 * z, a3 * x + a4 * y + a5 * z, a6 * x + a7 * y + a8 * z)
        return rots, pos, axes

    def frames_of(self, q: list[float]) -> tuple[list[Mat3], list[Vec3], list[Vec3]]:
        """:meth:`frames` of ``q``, reused when ``q`` is one of the last few poses asked for or
        :meth:`remember`-ed. The lists are shared: callers must not change them."""
        key = tuple(q)
        hit = self.recent.get(key)
        if hit is None:
            hit = self.frames(q)
            self.remember(key, hit)
        return hit

    def remember(self, key: tuple[float, ...], frames: tuple[list[Mat3], list[Vec3], list[Vec3]]) -> None:
        """Keep ``frames`` as those of the pose ``key`` (see :meth:`frames_of`)."""
        recent = self.recent
        if len(recent) >= RECENT_POSES:
            for oldest in recent:  # the first is the oldest; a pop that cannot fail
                recent.pop(oldest, None)
                break
        recent[key] = frames

    def effector(self, rots: list[Mat3], pos: list[Vec3], effector: int) -> Vec3:
        """World position [m] of effector number ``effector`` from :meth:`frames`."""
        j = self.effector_joint[effector]
        x, y, z = mat3_apply(rots[j], self.effector_point[effector])
        t = pos[j]
        return (t[0] + x, t[1] + y, t[2] + z)


_CACHE: dict[int, tuple[weakref.ref[JointTree], Kernel]] = {}


def kernel_for(tree: JointTree) -> Kernel:
    """The kernel of ``tree``, built on first use and kept while the tree lives."""
    key = id(tree)
    hit = _CACHE.get(key)
    if hit is not None and hit[0]() is tree:
        return hit[1]
    kernel = Kernel(tree)

    # The cache is bound here: at interpreter exit a tree may die after the module's names
    # are gone, and the callback must still find it.
    def forget(_ref: weakref.ref[JointTree], key: int = key,
               cache: dict[int, tuple[weakref.ref[JointTree], Kernel]] = _CACHE) -> None:
        cache.pop(key, None)

    _CACHE[key] = (weakref.ref(tree, forget), kernel)
    return kernel
