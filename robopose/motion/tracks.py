"""Compiled per-joint tracks: what a timeline turns into before it is sampled.

Each joint gets its own track built from the key frames that set it; a key frame that
leaves a joint out (a masked pose) does not touch that joint's track. A track is a sorted
list of knots (time, value) and one segment between each pair: a key's hold becomes a
constant segment, the motion to the next key that sets the joint a segment of the earlier
key's interpolation. Before the first knot and after the last the value is held. A follower
(mimic joint) has no keys of its own: every sample sets it from its leader.

Samples are finite whenever the keys are: a track whose values are too large for the cubic's
coefficients (say a key at 1e308, where the secant alone overflows) is compiled in units of a
power of two (exact) and each sample is clipped into its segment's end values before it is
scaled back, so rounding cannot carry it past them (nor past the largest float); no shape leaves
them (the monotone cubic, the eased cubic, a line or a constant) but a smooth segment with a free
or aligned key tangent, whose bounds are widened by the most its slopes can carry it out
(``4/27 · h · (|m0| + |m1|)``). The slopes count towards the scale (``h · |m|``), so such a
segment's coefficients stay finite too.

Besides values, :meth:`Tracks.sample` gives velocities and accelerations: the derivatives of
the segment cubics (right-sided at a knot; zero before a track's first knot and from its last).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointTree
from robopose.model.mimic import MimicMap
from robopose.motion.interpolation import (
    CONST,
    HERMITE,
    LINE,
    SHAPE_OF,
    Interpolation,
    coefficients,
    pchip_slope,
)
from robopose.motion.poses import PartialPose
from robopose.motion.tangents import NO_TANGENTS, Tangent, TangentMap, TangentMode

_LARGEST = float(np.finfo(float).max)


@dataclass(frozen=True)
class KeySpec:
    """What a track needs of one key frame: time [s], hold [s], interpolation, resolved pose,
    and its stored tangents (joints left out are auto-clamped)."""

    time: float
    hold: float
    interpolation: Interpolation
    pose: PartialPose
    tangents: TangentMap = NO_TANGENTS


def _readonly(*arrays: np.ndarray) -> None:
    for a in arrays:
        a.setflags(write=False)


@dataclass(frozen=True, eq=False)
class Track:
    """One joint's curve: ``times``/``values`` per knot, ``shapes`` and ``coeffs`` (a, b, c,
    d of ``a + bτ + cτ² + dτ³``, τ in s since the segment's start) per segment.

    The value is ``scale`` times the polynomial: ``scale`` is 1 unless the values are too
    large for the coefficients to be finite (see the module's docstring).

    ``first_key``/``last_key`` give, for each segment, the indices of the timeline key frames
    it runs between (equal for a hold); the retime uses them to find what to stretch.
    ``key_knots`` maps each key frame that sets the joint to its (arrival, departure) knot
    indices (equal without a hold). ``reach`` [unit] is, per segment, how far its curve may
    leave its end values (nonzero only for a smooth segment with a free or aligned tangent).
    ``end_slopes`` (S, 2) [unit/s] are each segment's slopes at its start and its end.
    """

    times: np.ndarray
    values: np.ndarray
    shapes: np.ndarray
    coeffs: np.ndarray
    first_key: np.ndarray
    last_key: np.ndarray
    scale: float = 1.0
    key_knots: Mapping[int, tuple[int, int]] = field(default_factory=dict)
    reach: np.ndarray | None = None
    end_slopes: np.ndarray | None = None

    def slopes_at(self, key: int) -> tuple[float, float]:
        """The curve's slopes [unit/s] arriving at key frame ``key`` and leaving it (after its
        hold): the end slope of the segment that arrives, the start slope of the one that
        leaves; 0 where there is none. Raises KeyError for a key that does not set the joint."""
        arrival, departure = self.key_knots[key]
        slopes = self.end_slopes if self.end_slopes is not None else np.zeros((len(self.shapes), 2))
        slope_in = float(slopes[arrival - 1, 1]) if arrival > 0 else 0.0
        slope_out = float(slopes[departure, 0]) if departure < len(slopes) else 0.0
        return slope_in, slope_out

    @property
    def knots(self) -> int:
        return len(self.times)


def _track(keys: Sequence[KeySpec], name: str, default: float) -> Track:
    times: list[float] = []
    values: list[float] = []
    kinds: list[Interpolation | None] = []  # None: a hold
    first: list[int] = []
    last: list[int] = []
    key_knots: dict[int, tuple[int, int]] = {}
    previous: int | None = None
    for k, key in enumerate(keys):
        if name not in key.pose:
            continue
        value = key.pose[name]
        if previous is not None:
            kinds.append(keys[previous].interpolation)
            first.append(previous)
            last.append(k)
        arrival = len(times)
        times.append(key.time)
        values.append(value)
        if key.hold > 0.0:
            kinds.append(None)
            first.append(k)
            last.append(k)
            times.append(key.time + key.hold)
            values.append(value)
        key_knots[k] = (arrival, len(times) - 1)
        previous = k
    if not times:
        times, values = [0.0], [default]
    t, v = np.array(times), np.array(values)
    shapes = np.array([CONST if k is None else SHAPE_OF[k] for k in kinds], dtype=np.int8)
    h = np.diff(t)
    sides = _tangent_sides(keys, name, key_knots, kinds)
    peak = float(np.max(np.abs(v)))
    for segment, end, tangent in sides:
        slope = tangent.out_slope if end == 0 else tangent.in_slope
        if slope is not None:  # free or aligned: the slope, not the values, may set the scale
            # (a reach beyond the largest float is clipped there, so it counts as that)
            peak = max(peak, min(abs(slope) * float(h[segment]), _LARGEST))
    scale = scale_for(peak)
    vs = v / scale  # exact: the scale is a power of two
    m0, m1 = _slopes(t, vs, shapes, kinds)
    widened = np.zeros(len(h), dtype=bool)
    for segment, end, tangent in sides:
        slope = tangent.out_slope if end == 0 else tangent.in_slope
        if tangent.mode is TangentMode.VECTOR:  # the side's secant, towards the neighbour
            value = (vs[segment + 1] - vs[segment]) / h[segment]
        else:
            assert slope is not None
            value = slope / scale
            widened[segment] = True
        (m0 if end == 0 else m1)[segment] = value
    coeffs = coefficients(shapes, vs[:-1], vs[1:], h, m0, m1) if len(h) else np.zeros((0, 4))
    line = shapes == LINE
    with np.errstate(over="ignore"):
        secant = np.where(line, coeffs[:, 1], 0.0)
        end_slopes = np.stack([np.where(line, secant, m0), np.where(line, secant, m1)], axis=1) * scale
    reach = None
    if widened.any():
        with np.errstate(over="ignore"):
            extra = 4.0 / 27.0 * h * (np.abs(m0) + np.abs(m1)) * scale
        reach = np.where(widened, np.minimum(extra, _LARGEST), 0.0)
        _readonly(reach)
    arrays = (t, v, shapes, coeffs, np.array(first, dtype=int), np.array(last, dtype=int))
    _readonly(*arrays, end_slopes)
    return Track(*arrays, scale=scale, key_knots=key_knots, reach=reach, end_slopes=end_slopes)


def _tangent_sides(keys: Sequence[KeySpec], name: str, key_knots: Mapping[int, tuple[int, int]],
                   kinds: Sequence[Interpolation | None]) -> list[tuple[int, int, Tangent]]:
    """The smooth segment ends a stored tangent of joint ``name`` sets: (segment, end, tangent)
    with end 0 for a segment's start (a key's out side), 1 for its end (the in side)."""
    sides = []
    for k, (arrival, departure) in key_knots.items():
        tangent = keys[k].tangents.get(name)
        if tangent is None:
            continue
        if arrival > 0 and kinds[arrival - 1] is Interpolation.SMOOTH:
            sides.append((arrival - 1, 1, tangent))
        if departure < len(kinds) and kinds[departure] is Interpolation.SMOOTH:
            sides.append((departure, 0, tangent))
    return sides


# Below this magnitude [rad or m] no coefficient can overflow: segments last ≥ 0.5 µs, so
# |d| ≤ ~1e20 · 2^64 and the products of Horner's rule stay far below 1e308.
UNSCALED = 2.0**64


def scale_for(peak: float) -> float:
    """The power of two a track with largest |value| ``peak`` is compiled in (1 when small)."""
    if peak <= UNSCALED:
        return 1.0
    return math.ldexp(1.0, math.frexp(peak)[1] - 1)  # values / scale ∈ (-2, 2)


def _slopes(t: np.ndarray, v: np.ndarray, shapes: np.ndarray, kinds: list) -> tuple[np.ndarray, np.ndarray]:
    """End slopes of each segment [unit/s] (used by Hermite segments).

    Smooth segments take the PCHIP slope at each knot from the secants either side; a side
    that is a hold, a step, an eased segment or the end of the track counts as a zero
    secant (it is at rest there), so a smooth curve meets it with zero velocity. Eased
    segments have zero end slopes.
    """
    segments = len(shapes)
    h = np.diff(t)
    moving = (shapes == LINE) | np.array([k is Interpolation.SMOOTH for k in kinds], dtype=bool)
    secant = np.zeros(segments)
    secant[moving] = np.diff(v)[moving] / h[moving]
    knot = np.zeros(len(t))
    for i in range(1, len(t) - 1):
        knot[i] = pchip_slope(secant[i - 1], secant[i], h[i - 1], h[i])
    m0 = np.zeros(segments)
    m1 = np.zeros(segments)
    for s in range(segments):
        if shapes[s] == HERMITE and kinds[s] is Interpolation.SMOOTH:
            m0[s], m1[s] = knot[s], knot[s + 1]
    return m0, m1


@dataclass(frozen=True, eq=False)
class Tracks:
    """All joints' tracks of a timeline, in tree order, with fast sampling.

    For vectorised sampling every joint's knots are laid end to end on one time axis, each
    joint's block shifted clear of the previous one, so a single ``searchsorted`` finds the
    segment of every (joint, time) pair; a sentinel constant segment after each joint's last
    knot holds its final value.
    """

    names: tuple[str, ...]
    tracks: tuple[Track, ...]
    _knots: np.ndarray = field(repr=False)  # shifted knot times, all joints
    _starts: np.ndarray = field(repr=False)  # unshifted segment start times
    _coeffs: np.ndarray = field(repr=False)  # (K, 4), one sentinel per joint
    _offsets: np.ndarray = field(repr=False)  # shift of each joint's block [s]
    _first: np.ndarray = field(repr=False)  # first knot time of each joint
    _last: np.ndarray = field(repr=False)  # last knot time of each joint
    _lists: tuple = field(repr=False)  # per joint (times, coeff rows, scale, segment bounds)
    _columns: tuple = field(repr=False)  # the coefficient columns a, b, c, d, contiguous
    _bounds: tuple | None = field(repr=False)  # per row scale, scaled and plain segment bounds
    _mimic: MimicMap | None = field(default=None, repr=False)  # followers set from leaders
    _lengths: np.ndarray | None = field(default=None, repr=False)  # each row's duration [s]

    @classmethod
    def build(cls, tree: JointTree, keys: Sequence[KeySpec]) -> Tracks:
        default = tree.zero_pose().q
        tracks = tuple(_track(keys, n, float(default[i])) for i, n in enumerate(tree.names))
        lo = min(float(tr.times[0]) for tr in tracks)
        hi = max(float(tr.times[-1]) for tr in tracks)
        span = hi - lo + 1.0
        offsets = np.arange(len(tracks)) * span - lo
        knots, starts, coeffs, lists, scales, lowers, uppers = [], [], [], [], [], [], []
        for track, offset in zip(tracks, offsets):
            sentinel = np.array([[track.values[-1] / track.scale, 0.0, 0.0, 0.0]])
            rows = np.vstack([track.coeffs, sentinel])
            ends = np.append(track.values, track.values[-1])
            lower, upper = np.minimum(ends[:-1], ends[1:]), np.maximum(ends[:-1], ends[1:])
            if track.reach is not None:  # free or aligned slopes may carry a segment out
                reach, big = np.append(track.reach, 0.0), _LARGEST
                with np.errstate(over="ignore"):
                    lower, upper = np.maximum(lower - reach, -big), np.minimum(upper + reach, big)
            knots.append(track.times + offset)
            starts.append(track.times)
            coeffs.append(rows)
            scales.append(np.full(len(rows), track.scale))
            lowers.append(lower)
            uppers.append(upper)
            bounds = None
            if track.scale != 1.0:
                bounds = tuple(b.tolist() for b in (lower / track.scale, upper / track.scale, lower, upper))
            lists.append((track.times.tolist(), rows.tolist(), track.scale, bounds))
        first = np.array([tr.times[0] for tr in tracks])
        last = np.array([tr.times[-1] for tr in tracks])
        arrays = (np.concatenate(knots), np.concatenate(starts), np.vstack(coeffs), offsets, first, last)
        columns = tuple(np.ascontiguousarray(arrays[2][:, k]) for k in range(4))
        _readonly(*arrays, *columns)
        scaled = None
        if any(tr.scale != 1.0 for tr in tracks):
            lower, upper, scale = np.concatenate(lowers), np.concatenate(uppers), np.concatenate(scales)
            scaled = (scale, lower / scale, upper / scale, lower, upper)
            _readonly(*scaled)
        mimic = tree.mimic_map if tree.followers else None
        lengths = np.concatenate([np.append(np.diff(tr.times), np.inf) for tr in tracks])
        _readonly(lengths)
        return cls(tree.names, tracks, *arrays, tuple(lists), columns, scaled, mimic, lengths)

    def sample(self, times: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Joint values at ``times`` [s], shape (T, N); with ``derivative`` 1 the velocities
        [unit/s], with 2 the accelerations [unit/s²] of the curves.

        Derivatives are right-sided at a knot (the segment that starts there), zero before a
        track's first knot and from its last (the ends are held), and zero on a step segment
        (its jump at the next knot has no finite velocity; the pre-flight's differences show
        it). A follower's are its leader's times its multiplier.
        """
        if derivative not in (0, 1, 2):
            raise ModelError(f"derivative must be 0 (value), 1 (velocity) or 2 (acceleration), "
                             f"got {derivative!r}")
        t = np.asarray(times, dtype=float).reshape(1, -1)
        if np.isnan(t).any():
            raise ModelError("sample times must be numbers of seconds, got nan")
        clipped = np.clip(t, self._first[:, None], self._last[:, None])  # (N, T)
        shifted = (clipped + self._offsets[:, None]).ravel()
        if t.size > 1 and np.all(t[0, 1:] >= t[0, :-1]):
            # Sorted queries (the usual case): count the knots at or before each query by
            # placing the few knots among the many queries, instead of a search per query.
            where = np.searchsorted(shifted, self._knots, side="left")
            index = np.cumsum(np.bincount(where, minlength=shifted.size + 1)[:-1]) - 1
        else:
            index = np.searchsorted(self._knots, shifted, side="right") - 1
        # A query within an ulp of a knot may round, once shifted, into the neighbouring
        # segment: its local time is kept within that segment, which gives the knot's value
        # instead of the neighbour's curve extrapolated past its end.
        tau = clipped.ravel() - self._starts[index]
        if self._lengths is not None:
            tau = np.minimum(np.maximum(tau, 0.0), self._lengths[index])
        if derivative:
            return self._derivative(t, index, tau, derivative)
        a, b, c, d = self._columns
        q = ((d[index] * tau + c[index]) * tau + b[index]) * tau + a[index]
        if self._bounds is not None:
            # Clipped once scaled (no overflow) and once unscaled (a value whose scaled form
            # was subnormal lost bits): every sample lies within its segment's end values.
            scale, lower_s, upper_s, lower, upper = self._bounds
            q = np.clip(np.clip(q, lower_s[index], upper_s[index]) * scale[index],
                        lower[index], upper[index])
        out = np.ascontiguousarray(q.reshape(clipped.shape).T)
        return out if self._mimic is None else self._mimic.complete(out)

    def _derivative(self, t: np.ndarray, index: np.ndarray, tau: np.ndarray, order: int) -> np.ndarray:
        _, b, c, d = self._columns
        with np.errstate(over="ignore", invalid="ignore"):
            if order == 1:
                r = (3.0 * d[index] * tau + 2.0 * c[index]) * tau + b[index]
            else:
                r = 6.0 * d[index] * tau + 2.0 * c[index]
            if self._bounds is not None:
                r = r * self._bounds[0][index]
        r = r.reshape(len(self.tracks), -1)
        inside = (t >= self._first[:, None]) & (t < self._last[:, None])
        out = np.ascontiguousarray(np.where(inside, r, 0.0).T)
        if self._mimic is not None and self._mimic.followers:
            mimic = self._mimic
            out[:, list(mimic.followers)] = np.asarray(mimic.multipliers) * out[:, list(mimic.leaders)]
        return out

    def sample_one(self, t: float) -> list[float]:
        """Joint values at one time [s], in plain floats (the per-sample path)."""
        if t != t:
            raise ModelError("a sample time must be a number of seconds, got nan")
        out = []
        for (times, rows, scale, bounds), lo, hi in zip(self._lists, self._first.tolist(),
                                                        self._last.tolist()):
            tc = lo if t < lo else (hi if t > hi else t)
            i = bisect.bisect_right(times, tc) - 1
            a, b, c, d = rows[i]
            tau = tc - times[i]
            q = ((d * tau + c) * tau + b) * tau + a
            if bounds is not None:
                q = min(max(min(max(q, bounds[0][i]), bounds[1][i]) * scale, bounds[2][i]), bounds[3][i])
            out.append(q)
        return out if self._mimic is None else self._mimic.complete_list(out)
