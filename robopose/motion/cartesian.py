"""Straight-line segments: an effector's point moves on the line between two key frames.

A :class:`LinePath` on segment ``i`` (from key ``i``'s departure to key ``i + 1``'s time) puts
its effector on the straight line from where key ``i``'s pose holds it to where key ``i + 1``'s
does (the forward kinematics of the timeline's poses at those times), at the fraction
``s(u)`` of the way at the fraction ``u`` of the segment's time: ``u`` for a ``linear`` key,
``3u² − 2u³`` (at rest at both keys) for ``smooth`` and ``ease``. The joint values are solved
once (:mod:`robopose.motion.line_track`) on a grid at :data:`LINE_RATE_HZ`, from key ``i``'s
pose, each sample warm from the one before; the grid is refined where a monotone cubic
through the solved samples would leave the line by more than the tolerance, so every
sample anyone takes is within :data:`LINE_TOLERANCE` × reach of the line. A solution is kept
per timeline, segment and effector, so the player's chunks and the editor's frames
interpolate and never solve again.

A sample the arm cannot reach within that tolerance, or a joint step between two grid samples
larger than :data:`MAX_STEP` (the line passes a place where the arm must flip), is a
:class:`PathError` naming the time [s] and the distance along the line [m] where it happens.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointKind
from robopose.model.kinematics import effector_positions, joint_frames
from robopose.motion.interpolation import Interpolation
from robopose.motion.line_track import ChainJacobian, solve_sample
from robopose.motion.timeline import Timeline

LINE_RATE_HZ = 100.0  # [Hz] the grid the joint values are solved on
LINE_TOLERANCE = 1e-4  # the largest distance from the line, × the arm's reach
SOLVE_TOLERANCE = 1e-5  # each solved sample's residual, × reach (room for the interpolation)
MAX_STEP = 0.15  # [rad] per grid sample (15 rad/s at 100 Hz); a prismatic joint: this × reach [m]
MAX_REFINEMENTS = 8  # halvings of a grid interval where the interpolation strays


class PathFailure(Enum):
    """Why a straight line cannot be followed."""

    UNREACHABLE = "unreachable"  # the arm cannot put the effector on the line there
    DISCONTINUOUS = "discontinuous"  # a joint would jump between two samples (a branch flip)


class PathError(ModelError):
    """A straight-line segment the arm cannot follow.

    ``time`` [s] is on the timeline, ``distance`` [m] how far along the line (of ``length``
    [m]) it happens, ``residual`` [m] how far off the line the effector stays there; for a
    discontinuity ``joint`` and ``step`` [rad or m] name the jump.
    """

    def __init__(self, message: str, *, segment: int, effector: str, failure: PathFailure,
                 time: float, distance: float, length: float, residual: float = 0.0,
                 joint: str | None = None, step: float = 0.0) -> None:
        super().__init__(message, subject=effector)
        self.segment, self.effector, self.failure = segment, effector, failure
        self.time, self.distance, self.length = time, distance, length
        self.residual, self.joint, self.step = residual, joint, step


@dataclass(frozen=True)
class LinePath:
    """The segment after a key frame runs ``effector``'s point on a straight line."""

    effector: str


@dataclass(frozen=True)
class StraightPaths(Mapping[int, LinePath]):
    """The straight-line segments of a timeline, by segment index (the key that starts it)."""

    items_: tuple[tuple[int, LinePath], ...] = field(default=())

    @classmethod
    def of(cls, paths: Mapping[int, LinePath] | None = None) -> StraightPaths:
        return cls(tuple(sorted((paths or {}).items())))

    def __getitem__(self, segment: int) -> LinePath:
        return dict(self.items_)[segment]

    def __iter__(self) -> Iterator[int]:
        return (segment for segment, _ in self.items_)

    def __len__(self) -> int:
        return len(self.items_)

    def validate(self, timeline: Timeline) -> None:
        """Raise :class:`ModelError` for a segment or effector ``timeline`` does not have."""
        names = timeline.tree.effector_names
        for segment, path in self.items_:
            if not isinstance(path, LinePath):
                raise ModelError(f"segment {segment}: expected a LinePath, got {type(path).__name__}")
            if not 0 <= segment < len(timeline) - 1:
                raise ModelError(f"segment {segment}: a straight line needs key frames {segment} and "
                                 f"{segment + 1}; the timeline has {len(timeline)}")
            if path.effector not in names:
                raise ModelError(f"segment {segment}: unknown effector {path.effector!r}; the arm's "
                                 f"effectors: {', '.join(names) or '(none)'}", subject=path.effector)
            if timeline[segment].interpolation is Interpolation.STEP:
                raise ModelError(f"segment {segment}: a straight line cannot follow a step key frame "
                                 "(it jumps); use linear, smooth or ease")

    def carried(self, old: Timeline, new: Timeline) -> StraightPaths:
        """The paths of ``old`` on ``new``, an edit of it: by index while the number of keys
        stays (a retime, a new pose), else on the key that started them where ``new`` still
        has it unchanged (a key added or deleted elsewhere); a path whose key went, goes."""
        if len(old) == len(new):
            return self
        index = {key: i for i, key in enumerate(new.keys)}
        kept = ((index.get(old[s]), p) for s, p in self.items_)
        return StraightPaths(tuple((s, p) for s, p in kept if s is not None and s < len(new) - 1))

    def overlay(self, timeline: Timeline, times: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``q`` (T, N), the timeline's samples at ``times`` [s], with every straight segment's
        solved samples put in (a new array when anything changes)."""
        if not self.items_:
            return q
        out = np.array(q, dtype=float)
        for segment, path in self.items_:
            solved = solve_line(timeline, segment, path)
            inside = (times >= solved.times[0]) & (times <= solved.times[-1])
            if inside.any():
                out[inside] = solved.sample(times[inside])
        return out


def time_law(interpolation: Interpolation, u: np.ndarray) -> np.ndarray:
    """The fraction of the line covered at the fraction ``u`` ∈ [0, 1] of the segment's time."""
    u = np.clip(u, 0.0, 1.0)
    return u if interpolation is Interpolation.LINEAR else u * u * (3.0 - 2.0 * u)


def _slopes(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Monotone cubic (Fritsch–Butland) slopes at knots ``t`` (K,) of values ``y`` (K, N)."""
    h = np.diff(t)[:, None]
    d = np.diff(y, axis=0) / h
    m = np.zeros_like(y)
    if len(t) == 2:
        m[:] = d[0]
        return m
    w1, w2 = 2 * h[1:] + h[:-1], h[1:] + 2 * h[:-1]
    same = d[:-1] * d[1:] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = (w1 + w2) / (w1 / d[:-1] + w2 / d[1:])
    m[1:-1] = np.where(same, mean, 0.0)
    for end, (h0, h1, d0, d1) in ((0, (h[0], h[1], d[0], d[1])), (-1, (h[-1], h[-2], d[-1], d[-2]))):
        edge = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)  # three-point, kept shape-preserving
        edge = np.where(np.sign(edge) != np.sign(d0), 0.0, edge)
        m[end] = np.where((np.sign(d0) != np.sign(d1)) & (np.abs(edge) > 3 * np.abs(d0)), 3 * d0, edge)
    return m


@dataclass(frozen=True, eq=False)
class SolvedLine:
    """A straight segment's joint values (K, N) at knot ``times`` (K,) [s] and their monotone
    cubic's ``slopes``; ``error`` is the largest distance from the line [m] found at the knots
    and at every interval's midpoint."""

    times: np.ndarray
    q: np.ndarray
    slopes: np.ndarray
    error: float

    def sample(self, times: np.ndarray) -> np.ndarray:
        """Joint values (T, N) at ``times`` [s] within the segment."""
        t = np.clip(np.asarray(times, dtype=float), self.times[0], self.times[-1])
        k = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        h = (self.times[k + 1] - self.times[k])[:, None]
        x = ((t - self.times[k])[:, None]) / h
        y0, y1, m0, m1 = self.q[k], self.q[k + 1], self.slopes[k], self.slopes[k + 1]
        x2, x3 = x * x, x * x * x
        return ((2 * x3 - 3 * x2 + 1) * y0 + (x3 - 2 * x2 + x) * h * m0
                + (-2 * x3 + 3 * x2) * y1 + (x3 - x2) * h * m1)


class _Line:
    """One segment's line: the targets [m] at any time and the failures, worded."""

    def __init__(self, timeline: Timeline, segment: int, path: LinePath) -> None:
        self.timeline, self.segment, self.effector = timeline, segment, path.effector
        self.t0, self.t1 = timeline[segment].departure, timeline[segment + 1].time
        self.law = timeline[segment].interpolation
        self.index = timeline.tree.effector_index(path.effector)
        ends = timeline.sample_many(np.array([self.t0, self.t1]))
        self.a, self.b = (effector_positions(timeline.tree, joint_frames(timeline.tree, q))[self.index]
                          for q in ends)
        self.length = float(np.linalg.norm(self.b - self.a))

    def fraction(self, times: np.ndarray) -> np.ndarray:
        return time_law(self.law, (np.asarray(times) - self.t0) / (self.t1 - self.t0))

    def targets(self, times: np.ndarray) -> np.ndarray:
        return self.a + self.fraction(times)[:, None] * (self.b - self.a)

    def error(self, kind: PathFailure, time: float, what: str, **values: float | str) -> PathError:
        distance = float(self.fraction(np.array([time]))[0]) * self.length
        message = (f"segment {self.segment} (key frames {self.segment}→{self.segment + 1}), straight "
                   f"line of {self.effector}: {what} at {time:.3f} s, {distance:.4f} m along the "
                   f"{self.length:.4f} m line")
        return PathError(message, segment=self.segment, effector=self.effector, failure=kind,
                         time=time, distance=distance, length=self.length, **values)  # type: ignore[arg-type]


def _positions(tree, q: np.ndarray, index: int) -> np.ndarray:
    return np.array([effector_positions(tree, joint_frames(tree, row))[index] for row in q])


@functools.lru_cache(maxsize=64)
def solve_line(timeline: Timeline, segment: int, path: LinePath,
               rate_hz: float = LINE_RATE_HZ) -> SolvedLine:
    """Solve segment ``segment`` of ``timeline`` as a straight line of ``path.effector``.

    Raises :class:`PathError` where the line leaves the reachable space or a joint would
    jump by more than :data:`MAX_STEP` between two samples. Kept per arguments, so sampling
    the same timeline again interpolates the kept solution.
    """
    line = _Line(timeline, segment, path)
    tree = timeline.tree
    reach = tree.reach
    tol, solve_tol = LINE_TOLERANCE * reach, SOLVE_TOLERANCE * reach
    bound = np.array([MAX_STEP * (reach if k is JointKind.PRISMATIC else 1.0) for k in tree.kinds])
    count = max(2, int(np.ceil((line.t1 - line.t0) * rate_hz))) + 1
    times = np.linspace(line.t0, line.t1, count)
    refs = timeline.sample_many(times)
    targets = line.targets(times)
    chain = ChainJacobian(tree, path.effector)
    q = np.empty_like(refs)
    q[0] = refs[0]
    for k in range(1, count):
        sample = solve_sample(chain, q[k - 1], refs[k], targets[k], solve_tol)
        if sample.residual > tol:
            raise line.error(PathFailure.UNREACHABLE, float(times[k]),
                             f"leaves the reachable space (the effector stays {sample.residual * 1000:.3g} "
                             "mm off the line)", residual=sample.residual)
        q[k] = refs[k] if k == count - 1 else sample.q
        jump = np.abs(q[k] - q[k - 1]) - bound
        if (jump > 0).any():
            j = int(np.argmax(jump))
            step = float(q[k, j] - q[k - 1, j])
            reason = ("would arrive at the next key frame in another pose" if k == count - 1 else
                      "would flip")
            raise line.error(PathFailure.DISCONTINUOUS, float(times[k]),
                             f"{tree.names[j]} {reason}, a step of {step:+.3g} between two samples "
                             f"(at most {bound[j]:g} in {1000 / rate_hz:g} ms)",
                             joint=tree.names[j], step=step)
    return _refined(line, chain, times, q, tol, solve_tol)


def _refined(line: _Line, chain: ChainJacobian, times: np.ndarray, q: np.ndarray,
             tol: float, solve_tol: float) -> SolvedLine:
    """The solution with samples added at the midpoints where the interpolation strays."""
    tree = line.timeline.tree
    for _ in range(MAX_REFINEMENTS + 1):
        error = float(np.max(np.linalg.norm(_positions(tree, q, line.index) - line.targets(times), axis=1)))
        solved = SolvedLine(times, q, _slopes(times, q), error)
        mids = 0.5 * (times[:-1] + times[1:])
        guess = solved.sample(mids)
        off = np.linalg.norm(_positions(tree, guess, line.index) - line.targets(mids), axis=1)
        error = max(error, float(np.max(off)))
        stray = np.flatnonzero(off > 0.5 * tol)
        if not len(stray):
            return SolvedLine(times, q, solved.slopes, error)
        refs = line.timeline.sample_many(mids[stray])
        extra = np.array([solve_sample(chain, guess[i], refs[n], line.targets(mids[i:i + 1])[0],
                                       solve_tol).q for n, i in enumerate(stray)])
        order = np.argsort(np.concatenate([times, mids[stray]]), kind="stable")
        times = np.concatenate([times, mids[stray]])[order]
        q = np.concatenate([q, extra])[order]
    i = int(stray[0])  # no curve between the samples stays on the line: the arm whips round
    jump = np.abs(q[i + 1] - q[i])
    j = int(np.argmax(jump))
    step = float(q[i + 1, j] - q[i, j])
    raise line.error(PathFailure.DISCONTINUOUS, float(mids[i]),
                     f"{tree.names[j]} would flip, a step of {step:+.3g} within "
                     f"{(times[i + 1] - times[i]) * 1000:.3g} ms that no curve follows on the line",
                     joint=tree.names[j], step=step, residual=float(off[i]))
