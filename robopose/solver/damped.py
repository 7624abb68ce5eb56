"""Damped linear least squares for the polish: ``dq`` minimising ``|r − J dq|² + λ |dq|²``.

Small systems in pure Python (numpy costs about a microsecond per call on tiny arrays): a 3-row
system by cofactors, others by a Cholesky factorisation in whichever of joint space or task
space is smaller; from 4×4 both ways numpy is faster (measured) and takes over.
"""

from __future__ import annotations

from collections.abc import Sequence
from operator import mul

import numpy as np


def cholesky_solve(m: list[list[float]], b: list[float]) -> list[float] | None:
    """Solve ``m x = b`` for a small symmetric positive definite ``m``; None if it is not."""
    n = len(b)
    low = [[0.0] * n for _ in range(n)]
    for i in range(n):
        row = low[i]
        mi = m[i]
        for k in range(i + 1):
            rk = low[k]
            acc = mi[k]
            for t in range(k):
                acc -= row[t] * rk[t]
            if k == i:
                if acc <= 0.0:
                    return None
                row[i] = acc**0.5
            else:
                row[k] = acc / rk[k]
    y = [0.0] * n
    for i in range(n):
        acc = b[i]
        row = low[i]
        for t in range(i):
            acc -= row[t] * y[t]
        y[i] = acc / row[i]
    for i in range(n - 1, -1, -1):
        acc = y[i]
        for t in range(i + 1, n):
            acc -= low[t][i] * y[t]
        y[i] = acc / low[i][i]
    return y


def damped_step3(cols: Sequence[Sequence[float]], r: Sequence[float], lam: float) -> list[float] | None:
    """:func:`damped_step` for one target, with the 3×3 system solved by cofactors."""
    xx = yy = zz = lam
    xy = xz = yz = 0.0
    for cx, cy, cz in cols:
        xx += cx * cx
        yy += cy * cy
        zz += cz * cz
        xy += cx * cy
        xz += cx * cz
        yz += cy * cz
    solved = solve3(xx, yy, zz, xy, xz, yz, r)
    if solved is None:
        return None
    yx, yy_, yz_ = solved
    return [cx * yx + cy * yy_ + cz * yz_ for cx, cy, cz in cols]


def solve3(xx: float, yy: float, zz: float, xy: float, xz: float, yz: float,
           r: Sequence[float]) -> tuple[float, float, float] | None:
    """``m⁻¹ r`` for the symmetric 3×3 ``m`` of diagonal ``xx, yy, zz`` and off-diagonal ``xy, xz,
    yz``, by cofactors; None unless ``m`` is positive definite (its determinant > 0). Scalars only,
    so the compiled polish compiles it."""
    c00, c01, c02 = yy * zz - yz * yz, xz * yz - xy * zz, xy * yz - xz * yy
    det = xx * c00 + xy * c01 + xz * c02
    if not det > 0.0:
        return None
    c11, c12, c22 = xx * zz - xz * xz, xy * xz - xx * yz, xx * yy - xy * xy
    rx, ry, rz = r
    return ((c00 * rx + c01 * ry + c02 * rz) / det, (c01 * rx + c11 * ry + c12 * rz) / det,
            (c02 * rx + c12 * ry + c22 * rz) / det)


def damped_step_numpy(cols: list[list[float]], r: list[float], lam: float) -> list[float] | None:
    """:func:`damped_step` with numpy: from 4×4 systems up it beats Python loops (measured)."""
    a = np.array(cols)  # one row per joint: Jᵀ
    m, n = len(r), len(cols)
    try:
        if m <= n:
            mat = a.T @ a
            mat.flat[:: m + 1] += lam
            return (a @ np.linalg.solve(mat, r)).tolist()
        mat = a @ a.T
        mat.flat[:: n + 1] += lam
        return np.linalg.solve(mat, a @ np.asarray(r)).tolist()
    except np.linalg.LinAlgError:
        return None


def damped_step(cols: list[list[float]], r: list[float], lam: float) -> list[float] | None:
    """``dq`` minimising ``|r − J dq|² + lam |dq|²`` for ``J`` given by its columns."""
    m, n = len(r), len(cols)
    if m == 3:
        return damped_step3(cols, r, lam)
    if min(m, n) > 3:
        return damped_step_numpy(cols, r, lam)
    if m <= n:  # task space: dq = Jᵀ (J Jᵀ + lam I)⁻¹ r
        rows = list(zip(*cols))
        mat = [[sum(map(mul, ra, rb)) for rb in rows] for ra in rows]
        for a in range(m):
            mat[a][a] += lam
        y = cholesky_solve(mat, r)
        if y is None:
            return None
        return [sum(map(mul, c, y)) for c in cols]
    mat = [[sum(map(mul, ca, cb)) for cb in cols] for ca in cols]
    for a in range(n):
        mat[a][a] += lam
    return cholesky_solve(mat, [sum(map(mul, c, r)) for c in cols])


class DampedSystem:
    """:func:`damped_step` of one Jacobian and residual for any damping: the polish retries a
    rejected step with more damping, and for a system numpy solves the normal matrix
    (``J Jᵀ`` or ``Jᵀ J``, before the damping is added) is made once, the same bit for bit."""

    __slots__ = ("_cols", "_normal", "_r")

    def __init__(self, cols: list[list[float]], r: list[float]) -> None:
        self._cols, self._r = cols, r
        m, n = len(r), len(cols)
        self._normal = None
        if m != 3 and min(m, n) > 3:
            a = np.array(cols)  # one row per joint: Jᵀ
            if m <= n:
                self._normal = (a, a.T @ a, np.asarray(r, dtype=float), True)
            else:
                self._normal = (a, a @ a.T, a @ np.asarray(r), False)

    def step(self, lam: float) -> list[float] | None:
        """``dq`` minimising ``|r − J dq|² + lam |dq|²``; None if the system is singular."""
        if self._normal is None:
            return damped_step(self._cols, self._r, lam)
        a, normal, rhs, task = self._normal
        mat = normal.copy()
        mat.flat[:: len(mat) + 1] += lam
        try:
            return (a @ np.linalg.solve(mat, rhs)).tolist() if task else np.linalg.solve(mat, rhs).tolist()
        except np.linalg.LinAlgError:
            return None
