"""Key reduction: a densely sampled motion (a recording) becomes a few key frames per joint.

Each joint is reduced on its own, so each keeps its own keys (a key frame sets only the joints
keyed at its time, a :class:`~robopose.motion.poses.PartialPose`). The error is measured
against the curve the timeline plays between the kept keys — the monotone cubic (``SMOOTH``),
whose knot slopes depend on the neighbouring keys — at every recorded sample, so the motion
played back stays within the tolerance at every sample, not just at the kept keys.

The reduction is top-down, as Douglas–Peucker's: start from the first and last samples, and
while some segment's curve strays past the tolerance, key the sample where it strays most in
every such segment (all at once, each pass vectorised over the samples). A new key changes
the slopes at its neighbours, so the next pass measures again; keys only ever get added, and
a curve through every sample is exact there, so it ends. The curve is evaluated with the
formulas :mod:`robopose.motion.tracks` compiles (PCHIP slopes, zero slopes at a track's ends)
and kept a hair inside the tolerance, so the timeline's own sampling cannot round past it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointKind, JointTree
from robopose.motion.interpolation import HERMITE, Interpolation, coefficients, polynomial
from robopose.motion.poses import PartialPose
from robopose.motion.timeline import MIN_SEGMENT, Keyframe, Timeline

DEFAULT_REVOLUTE_TOLERANCE = math.radians(0.5)  # [rad]
DEFAULT_PRISMATIC_TOLERANCE = 0.0005  # [m]


@dataclass(frozen=True)
class KeyReduction:
    """A reduced motion: the ``timeline`` (times from 0 [s]), the keys kept per joint and the
    worst error per joint [rad or m] of the timeline against the samples."""

    timeline: Timeline
    joints: tuple[str, ...]
    keys: tuple[int, ...]
    worst: tuple[float, ...]
    samples: int

    @property
    def total_keys(self) -> int:
        """Joint keys kept, summed over the joints."""
        return sum(self.keys)


def joint_tolerances(tree: JointTree, joints: Sequence[str],
                     revolute: float = DEFAULT_REVOLUTE_TOLERANCE,
                     prismatic: float = DEFAULT_PRISMATIC_TOLERANCE) -> np.ndarray:
    """The tolerance of each of ``joints`` [rad or m]: ``revolute`` [rad] for a revolute joint,
    ``prismatic`` [m] for a prismatic one."""
    out = []
    for name in joints:
        kind = tree.joint(name).kind
        out.append(prismatic if kind is JointKind.PRISMATIC else revolute)
    return np.array(out, dtype=float)


def reduce_keys(tree: JointTree, joints: Sequence[str], times: np.ndarray, values: np.ndarray,
                tolerance: float | Sequence[float] | Mapping[str, float] | np.ndarray | None = None,
                ) -> KeyReduction:
    """Key frames that follow ``values`` (T, J) [rad or m] of ``joints`` at ``times`` (T,) [s]
    within ``tolerance`` [rad or m] per joint (one number for all, one per joint, or a mapping
    by name; default :func:`joint_tolerances`).

    Times must increase by at least 1 µs a sample; the timeline starts at the first one (its
    times are ``times - times[0]``). Every joint keeps its first and last sample.
    """
    names = tuple(joints)
    t = np.asarray(times, dtype=float)
    v = np.asarray(values, dtype=float)
    _check(tree, names, t, v)
    tol = _tolerances(tree, names, tolerance)
    t = t - t[0]
    kept = _reduce_all(t, v, tol)
    worst = tuple(float(np.max(np.abs(smooth_curve(t, v[:, j], k) - v[:, j])))
                  for j, k in enumerate(kept))
    timeline = _timeline(tree, names, t, v, kept)
    return KeyReduction(timeline, names, tuple(len(k) for k in kept), worst, len(t))


def _check(tree: JointTree, names: tuple[str, ...], t: np.ndarray, v: np.ndarray) -> None:
    for name in names:
        if name not in tree.independent:
            raise ModelError(f"joint {name!r} cannot be keyed: not an independent joint of the "
                             f"tree (keyable: {', '.join(tree.independent)})", name)
    if t.ndim != 1 or len(t) < 1:
        raise ModelError(f"a recording needs at least one sample time, got shape {t.shape}")
    if v.shape != (len(t), len(names)):
        raise ModelError(f"expected values of shape {(len(t), len(names))}, got {v.shape}")
    if not (np.isfinite(t).all() and np.isfinite(v).all()):
        raise ModelError("recorded times and values must be finite")
    if len(t) > 1 and not np.all(np.diff(t) >= MIN_SEGMENT):
        raise ModelError(f"recorded times must increase by at least {MIN_SEGMENT:g} s a sample")


def _tolerances(tree: JointTree, names: tuple[str, ...], tolerance) -> np.ndarray:
    if tolerance is None:
        tol = joint_tolerances(tree, names)
    elif isinstance(tolerance, Mapping):
        missing = [n for n in names if n not in tolerance]
        if missing:
            raise ModelError(f"no tolerance for joint(s) {', '.join(missing)}")
        tol = np.array([float(tolerance[n]) for n in names])
    else:
        tol = np.broadcast_to(np.asarray(tolerance, dtype=float), (len(names),)).copy()
    if not (np.isfinite(tol).all() and (tol > 0).all()):
        raise ModelError(f"a tolerance must be a positive number, got {tol.tolist()}")
    return tol


def _reduce_all(t: np.ndarray, v: np.ndarray, tol: np.ndarray) -> list[np.ndarray]:
    """Indices of the samples kept as keys, per joint (sorted, first and last included).

    The joints are reduced side by side: their samples are laid end to end, so one pass
    measures every joint; a joint's first and last keys are its ends (zero slope there)."""
    n, joints = v.shape
    if n <= 2:
        return [np.arange(n) for _ in range(joints)]
    values = np.ascontiguousarray(v.T).ravel()
    scale = np.repeat(1.0 / (tol * (1.0 - _MARGIN)), n)  # error × scale > 1: out of tolerance
    starts = np.arange(joints) * n
    is_key = np.zeros(n * joints, dtype=bool)
    is_key[starts] = is_key[starts + n - 1] = True
    local = np.tile(t, joints)
    while True:
        keys = np.flatnonzero(is_key)
        segment = np.minimum(np.cumsum(is_key) - 1, len(keys) - 2)
        ratio = np.abs(_smooth_blocks(local, values, keys, segment, n) - values) * scale
        ratio[keys] = 0.0
        peak = np.maximum.reduceat(ratio, keys[:-1])  # the worst of each segment
        if not peak.max() > 1.0:
            break
        at_peak = peak[segment]
        worst = np.flatnonzero((ratio == at_peak) & (at_peak > 1.0))
        first = np.ones(len(worst), dtype=bool)  # one key a segment: its first worst sample
        first[1:] = segment[worst][1:] != segment[worst][:-1]
        is_key[worst[first]] = True
    return [np.flatnonzero(is_key[s:s + n]) for s in starts]


# A key is kept a hair inside the tolerance, so that the timeline's own sampling (the same
# formulas, evaluated in another order) cannot round past it.
_MARGIN = 1e-9


def _smooth_blocks(t: np.ndarray, v: np.ndarray, keys: np.ndarray, segment: np.ndarray,
                   block: int) -> np.ndarray:
    """The timeline's ``SMOOTH`` curve through ``keys`` at every sample, for joints laid end to
    end in blocks of ``block`` samples (``t`` restarts in each block): PCHIP slopes at inner
    keys, zero at each block's first and last key (as :mod:`robopose.motion.tracks` compiles a
    track that starts and ends at rest)."""
    kt, kv = t[keys], v[keys]
    h = np.diff(kt)
    across = ~(h > 0.0)  # from one joint's last key to the next joint's first
    h[across] = 1.0
    secant = np.diff(kv) / h
    secant[across] = 0.0
    slope = np.zeros(len(keys))
    left, right = secant[:-1], secant[1:]
    w1 = 2.0 * h[1:] + h[:-1]
    w2 = h[1:] + 2.0 * h[:-1]
    product = left * right
    same = product > 0.0
    denominator = np.where(same, w1 * right + w2 * left, 1.0)
    slope[1:-1] = np.where(same, (w1 + w2) * product / denominator, 0.0)
    position = keys % block
    slope[(position == 0) | (position == block - 1)] = 0.0
    coeffs = coefficients(HERMITE, kv[:-1], kv[1:], h, slope[:-1], slope[1:])
    return polynomial(coeffs[segment], t - kt[segment])


def smooth_curve(t: np.ndarray, v: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """The monotone cubic (the timeline's ``SMOOTH``) through samples ``keys`` (sorted, the
    first and last included) of ``(t, v)``, at every time of ``t``."""
    if len(keys) < 2:
        return np.full(len(t), v[keys[0]] if len(keys) else np.nan)
    keys = np.asarray(keys)
    segment = np.clip(np.searchsorted(keys, np.arange(len(t)), side="right") - 1, 0, len(keys) - 2)
    return _smooth_blocks(t, v, keys, segment, len(t))


def _timeline(tree: JointTree, names: tuple[str, ...], t: np.ndarray, v: np.ndarray,
              kept: list[np.ndarray]) -> Timeline:
    """One key frame per sample that some joint keeps, setting the joints kept there."""
    rows: dict[int, dict[str, float]] = {}
    for j, name in enumerate(names):
        for i in kept[j].tolist():
            rows.setdefault(i, {})[name] = float(v[i, j])
    frames = [Keyframe(float(t[i]), PartialPose(tree, rows[i]), Interpolation.SMOOTH)
              for i in sorted(rows)]
    return Timeline(tree, frames)
