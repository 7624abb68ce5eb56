"""The rotation about an axis by an angle given as its cosine and sine, row-major, shared by the
CCD sweeps (floats) and the batch sweeps (numpy arrays: the same arithmetic element by element)."""

from __future__ import annotations

from typing import Any


def rotation_about(a: Any, c: Any, s: Any) -> tuple[Any, ...]:
    """The row-major 3×3 rotation about unit ``a`` = (ax, ay, az) by the angle with cosine ``c``
    and sine ``s`` (Rodrigues' formula), as nine entries; floats or arrays alike."""
    ax, ay, az = a
    t = 1.0 - c
    txy, txz, tyz = t * ax * ay, t * ax * az, t * ay * az
    sx, sy, sz = s * ax, s * ay, s * az
    return (t * ax * ax + c, txy - sz, txz + sy, txy + sz, t * ay * ay + c, tyz - sx,
            txz - sy, tyz + sx, t * az * az + c)  # fmt: skip
