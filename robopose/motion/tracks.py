"""Compiled per-joint tracks: what a timeline turns into before it is sampled.

Each joint gets its own track built from the key frames that set it; a key frame that
leaves a joint out (a masked pose) does not touch that joint's track. A track is a sorted
list of knots (time, value) and one segment between each pair: a key's hold becomes a
constant segment, the motion to the next key that sets the joint a segment of the earlier
key's interpolation. Before the first knot and after the last the value is held.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robopose.model import JointTree
from robopose.motion.interpolation import (
    CONST,
    HERMITE,
    LINE,
    SHAPE_OF,
    Interpolation,
    evaluate,
    evaluate_one,
    pchip_slope,
)
from robopose.motion.poses import PartialPose


@dataclass(frozen=True)
class KeySpec:
    """What a track needs of one key frame: time [s], hold [s], interpolation, resolved pose."""

    time: float
    hold: float
    interpolation: Interpolation
    pose: PartialPose


@dataclass(frozen=True)
class Track:
    """One joint's curve. Arrays have one entry per knot (``times``, ``values``) or per segment.

    ``first_key``/``last_key`` give, for each segment, the indices of the timeline key frames
    it runs between (equal for a hold segment); the retime uses them to find which timeline
    segments to stretch.
    """

    times: np.ndarray
    values: np.ndarray
    shapes: np.ndarray
    slopes0: np.ndarray
    slopes1: np.ndarray
    first_key: np.ndarray
    last_key: np.ndarray
    interpolations: tuple[Interpolation | None, ...]

    @property
    def knots(self) -> int:
        return len(self.times)

    def sample(self, t: np.ndarray) -> np.ndarray:
        """Values at times ``t`` [s] (any shape)."""
        n = len(self.times)
        if n == 1:
            return np.full(np.shape(t), self.values[0])
        i = np.searchsorted(self.times, t, side="right") - 1
        np.clip(i, 0, n - 2, out=i)
        t0 = self.times[i]
        h = self.times[i + 1] - t0
        u = np.clip((t - t0) / h, 0.0, 1.0)
        return evaluate(self.shapes[i], u, self.values[i], self.values[i + 1], h,
                        self.slopes0[i], self.slopes1[i])

    def sample_one(self, t: float, times: list[float], values: list[float]) -> float:
        """The value at one time ``t`` [s]; ``times``/``values`` are this track as lists."""
        n = len(times)
        if n == 1:
            return values[0]
        i = min(max(bisect.bisect_right(times, t) - 1, 0), n - 2)
        t0 = times[i]
        h = times[i + 1] - t0
        u = min(max((t - t0) / h, 0.0), 1.0)
        return evaluate_one(int(self.shapes[i]), u, values[i], values[i + 1], h,
                            float(self.slopes0[i]), float(self.slopes1[i]))

    def segment_index(self, t: float) -> int:
        """The segment that ``t`` [s] falls in, or −1 before the first / after the last knot."""
        if len(self.times) == 1 or t < self.times[0] or t > self.times[-1]:
            return -1
        return int(min(np.searchsorted(self.times, t, side="right") - 1, len(self.times) - 2))


def _track(keys: Sequence[KeySpec], name: str, default: float) -> Track:
    times: list[float] = []
    values: list[float] = []
    shapes: list[int] = []
    first: list[int] = []
    last: list[int] = []
    kinds: list[Interpolation | None] = []
    previous: int | None = None
    for k, key in enumerate(keys):
        if name not in key.pose:
            continue
        value = key.pose[name]
        if previous is not None:
            shapes.append(SHAPE_OF[keys[previous].interpolation])
            kinds.append(keys[previous].interpolation)
            first.append(previous)
            last.append(k)
        times.append(key.time)
        values.append(value)
        if key.hold > 0.0:
            shapes.append(CONST)
            kinds.append(None)
            first.append(k)
            last.append(k)
            times.append(key.time + key.hold)
            values.append(value)
        previous = k
    if not times:
        times, values = [0.0], [default]
    t = np.array(times)
    v = np.array(values)
    shape = np.array(shapes, dtype=np.int8)
    m0, m1 = _slopes(t, v, shape, kinds)
    arrays = [t, v, shape, m0, m1, np.array(first, dtype=int), np.array(last, dtype=int)]
    for a in arrays:
        a.setflags(write=False)
    return Track(*arrays, interpolations=tuple(kinds))


def _slopes(t: np.ndarray, v: np.ndarray, shape: np.ndarray, kinds: list) -> tuple[np.ndarray, np.ndarray]:
    """End slopes of each segment [unit/s].

    Smooth segments take the PCHIP slope at each knot from the secants either side; a side
    that is a hold, a step, an eased segment or the end of the track counts as a zero
    secant (it is at rest there), so a smooth curve meets them with zero velocity. Linear
    segments keep their own secant. Eased segments have zero end slopes.
    """
    segments = len(shape)
    h = np.diff(t)
    secant = np.zeros(segments)
    moving = (shape == LINE) | np.array([k is Interpolation.SMOOTH for k in kinds], dtype=bool)
    secant[moving] = np.diff(v)[moving] / h[moving]
    knot = np.zeros(len(t))
    for i in range(1, len(t) - 1):
        knot[i] = pchip_slope(secant[i - 1], secant[i], h[i - 1], h[i])
    m0 = np.zeros(segments)
    m1 = np.zeros(segments)
    for s in range(segments):
        if shape[s] == LINE:
            m0[s] = m1[s] = secant[s]
        elif shape[s] == HERMITE and kinds[s] is Interpolation.SMOOTH:
            m0[s], m1[s] = knot[s], knot[s + 1]
    return m0, m1


@dataclass(frozen=True)
class Tracks:
    """All joints' tracks of a timeline, in tree order, with fast sampling."""

    names: tuple[str, ...]
    tracks: tuple[Track, ...]

    @classmethod
    def build(cls, tree: JointTree, keys: Sequence[KeySpec]) -> Tracks:
        default = tree.zero_pose().q
        return cls(tree.names, tuple(_track(keys, n, float(default[i])) for i, n in enumerate(tree.names)))

    def sample(self, times: np.ndarray) -> np.ndarray:
        """Joint values at ``times`` [s], shape (T, N)."""
        t = np.asarray(times, dtype=float).reshape(-1)
        out = np.empty((t.size, len(self.tracks)))
        for j, track in enumerate(self.tracks):
            out[:, j] = track.sample(t)
        return out

    def sample_one(self, t: float) -> list[float]:
        """Joint values at one time [s], in plain floats (the per-sample path)."""
        return [tr.sample_one(t, ts, vs) for tr, ts, vs in zip(self.tracks, self._times, self._values)]

    @property
    def _times(self) -> tuple[list[float], ...]:
        cached = self.__dict__.get("_times_cache")
        if cached is None:
            cached = tuple(tr.times.tolist() for tr in self.tracks)
            object.__setattr__(self, "_times_cache", cached)
        return cached

    @property
    def _values(self) -> tuple[list[float], ...]:
        cached = self.__dict__.get("_values_cache")
        if cached is None:
            cached = tuple(tr.values.tolist() for tr in self.tracks)
            object.__setattr__(self, "_values_cache", cached)
        return cached
