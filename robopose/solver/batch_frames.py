"""Forward kinematics of many poses at once, component by component over numpy arrays.

The single solver's :class:`~robopose.solver.kernel.Kernel` evaluates one pose with Python floats;
here every float of that code becomes an (n,) array, one entry per problem, so each arithmetic
operation costs one numpy call whatever n is. Values are kept joint-major: ``q`` is (joints, n),
a vector is a 3-tuple of (n,) arrays and a rotation a row-major 9-tuple of them. Lengths in [m],
angles in [rad].
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robopose.solver.kernel import PRISMATIC, REVOLUTE, Kernel

Arr = np.ndarray
V3 = tuple[Arr, Arr, Arr]
R9 = tuple[Arr, Arr, Arr, Arr, Arr, Arr, Arr, Arr, Arr]

_IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
_ORIGIN = (0.0, 0.0, 0.0)


def needed_joints(kernel: Kernel, joints: Sequence[int]) -> tuple[int, ...]:
    """The joints whose frames place ``joints`` (the effectors' and the moving ones): every
    joint on their chains, in tree order."""
    out: set[int] = set()
    for j in joints:
        while j >= 0 and j not in out:
            out.add(j)
            j = kernel.parent[j]
    return tuple(sorted(out))


def frames(kernel: Kernel, joints: Sequence[int], q: Arr):
    """World rotation, origin [m] and unit axis of each joint in ``joints`` (tree order, closed
    under parents) for the joint values ``q`` (joints × n); lists indexed by joint, None elsewhere.

    The same arithmetic as :meth:`Kernel.frames`, each float an (n,) array.
    """
    n = q.shape[1]
    size = kernel.n
    rots: list = [None] * size
    pos: list = [None] * size
    axes: list = [None] * size
    kind, parent, consts, axial = kernel.kind, kernel.parent, kernel.consts, kernel.axial
    for i in joints:
        k, d, s, t, u = consts[i]
        p = parent[i]
        a = _IDENTITY if p < 0 else rots[p]
        tp = _ORIGIN if p < 0 else pos[p]
        a0, a1, a2, a3, a4, a5, a6, a7, a8 = a
        aligned = axial[i]
        if aligned is not None:
            x, y, z = t
            pos[i] = (tp[0] + a0 * x + a1 * y + a2 * z, tp[1] + a3 * x + a4 * y + a5 * z,
                      tp[2] + a6 * x + a7 * y + a8 * z)  # fmt: skip
            column, sign = aligned
            cq, sq = np.cos(q[i]), np.sin(q[i])
            if sign < 0:
                sq = -sq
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
            cq, sq = np.cos(q[i]), np.sin(q[i])
            b = tuple(k[m] + cq * d[m] + sq * s[m] for m in range(9))
        else:
            b = k
            if kind[i] == PRISMATIC:
                v = q[i]
                t = (t[0] + u[0] * v, t[1] + u[1] * v, t[2] + u[2] * v)
        b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
        rots[i] = (
            a0 * b0 + a1 * b3 + a2 * b6, a0 * b1 + a1 * b4 + a2 * b7, a0 * b2 + a1 * b5 + a2 * b8,
            a3 * b0 + a4 * b3 + a5 * b6, a3 * b1 + a4 * b4 + a5 * b7, a3 * b2 + a4 * b5 + a5 * b8,
            a6 * b0 + a7 * b3 + a8 * b6, a6 * b1 + a7 * b4 + a8 * b7, a6 * b2 + a7 * b5 + a8 * b8,
        )  # fmt: skip
        x, y, z = t
        pos[i] = (tp[0] + a0 * x + a1 * y + a2 * z, tp[1] + a3 * x + a4 * y + a5 * z,
                  tp[2] + a6 * x + a7 * y + a8 * z)  # fmt: skip
        x, y, z = u
        axes[i] = (a0 * x + a1 * y + a2 * z, a3 * x + a4 * y + a5 * z, a6 * x + a7 * y + a8 * z)
    for i in joints:  # a joint fixed to the world has float constants: make every entry (n,)
        pos[i] = _full(pos[i], n)
        axes[i] = _full(axes[i], n)
    return rots, pos, axes


def _full(v, n: int) -> V3:
    """``v`` with every component an (n,) array (a joint fixed to the world has float ones)."""
    x, y, z = (c if isinstance(c, np.ndarray) else np.full(n, float(c)) for c in v)
    return (x, y, z)


def positions(anchors: Sequence[tuple[int, tuple[float, float, float]]], rots, pos,
              vectors: Sequence[tuple[int, tuple[float, float, float]]] = ()) -> list[V3]:
    """World position [m] of each anchored point ``(joint, point in its frame)`` from :func:`frames`,
    then the world vector of each ``(joint, unit vector in its frame)`` of ``vectors`` (as
    :meth:`robopose.solver.problem.Problem.positions` lists its entries)."""
    out = []
    for j, (x, y, z) in anchors:
        r, t = rots[j], pos[j]
        out.append((t[0] + r[0] * x + r[1] * y + r[2] * z, t[1] + r[3] * x + r[4] * y + r[5] * z,
                    t[2] + r[6] * x + r[7] * y + r[8] * z))  # fmt: skip
    for j, (x, y, z) in vectors:
        r = rots[j]
        out.append((r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z,
                    r[6] * x + r[7] * y + r[8] * z))  # fmt: skip
    return out
