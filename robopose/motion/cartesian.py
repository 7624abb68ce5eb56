"""Straight-line segments: an effector's point moves on the line between two key frames.

A :class:`LinePath` on segment ``i`` (from key ``i``'s departure to key ``i + 1``'s time) puts
its effector on the straight line from where key ``i``'s pose holds it to where key ``i + 1``'s
does (the forward kinematics of the timeline's poses at those times), at the fraction
``s(u)`` of the way at the fraction ``u`` of the segment's time: ``u`` for a ``linear`` key,
``3u² − 2u³`` (at rest at both keys) for ``smooth`` and ``ease``. The joint values are solved
once on a grid at :data:`LINE_RATE_HZ`: all samples at once from the timeline's poses
(:mod:`robopose.motion.line_batch`), else sample after sample from key ``i``'s pose, each warm
from the one before (:mod:`robopose.motion.line_track`); the grid is refined where a monotone cubic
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
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointKind, JointTree
from robopose.motion.interpolation import Interpolation
from robopose.motion.line_batch import Goals, solve_batch
from robopose.motion.line_samples import SolvedLine, monotone_slopes
from robopose.motion.line_track import ChainJacobian, Goal, Placement, TrackedSample, solve_sample
from robopose.motion.timeline import Timeline
from robopose.motion.turns import Turn, base_axis, pitch_directions, slerp_directions, slerp_frames

LINE_RATE_HZ = 100.0  # [Hz] the grid the joint values are solved on
LINE_TOLERANCE = 1e-4  # the largest distance from the line, × the arm's reach; [rad] off the turn
SOLVE_TOLERANCE = 1e-5  # each solved sample's residual, × reach and [rad] (room for the cubic)
MAX_STEP = 0.15  # [rad] per grid sample (15 rad/s at 100 Hz); a prismatic joint: this × reach [m]
MAX_REFINEMENTS = 8  # halvings of a grid interval where the interpolation strays


class PathFailure(Enum):
    """Why a straight line cannot be followed."""

    UNREACHABLE = "unreachable"  # the arm cannot put the effector on the line there
    DISCONTINUOUS = "discontinuous"  # a joint would jump between two samples (a branch flip)


class PathError(ModelError):
    """A straight-line segment the arm cannot follow.

    ``time`` [s] is on the timeline, ``distance`` [m] how far along the line (of ``length``
    [m]) it happens, ``residual`` [m] how far off the line the effector stays there and
    ``angle`` [rad] how far off its turn; for a discontinuity ``joint`` and ``step`` [rad or m]
    name the jump.
    """

    def __init__(self, message: str, *, segment: int, effector: str, failure: PathFailure,
                 time: float, distance: float, length: float, residual: float = 0.0,
                 angle: float = 0.0, joint: str | None = None, step: float = 0.0) -> None:
        super().__init__(message, subject=effector)
        self.segment, self.effector, self.failure = segment, effector, failure
        self.time, self.distance, self.length = time, distance, length
        self.residual, self.angle, self.joint, self.step = residual, angle, joint, step


@dataclass(frozen=True)
class LinePath:
    """The segment after a key frame runs ``effector``'s point on a straight line, and turns
    its orientation as ``turn`` says; ``None``: as the effector's frame allows (its whole
    frame when it has an ``rpy``, its axis when it has only an ``axis``, else free)."""

    effector: str
    turn: Turn | None = None

    def __post_init__(self) -> None:
        if self.turn is not None:
            object.__setattr__(self, "turn", Turn(self.turn))

    def turn_on(self, tree: JointTree) -> Turn:
        """The turn in force for ``tree``'s effector."""
        if self.turn is not None:
            return self.turn
        eff = tree.effector(self.effector)
        return Turn.FRAME if eff.rpy is not None else Turn.DIRECTION if eff.axis is not None else Turn.FREE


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
            if path.turn is Turn.PITCH:
                try:
                    base_axis(timeline.tree, path.effector)
                except ModelError as exc:
                    raise ModelError(f"segment {segment}: {exc}", subject=path.effector) from None

    def carried(self, old: Timeline, new: Timeline) -> StraightPaths:
        """The paths of ``old`` on ``new``, an edit of it: by index while the number of keys
        stays (a retime, a new pose), else on the key that started them where ``new`` still
        has it unchanged (a key added or deleted elsewhere); a path whose key went, or whose
        key became a step (it jumps: no line to run), goes."""
        index = {key: i for i, key in enumerate(new.keys)}
        kept = [(s if len(old) == len(new) else index.get(old[s]), p) for s, p in self.items_]
        return StraightPaths(tuple((s, p) for s, p in kept if s is not None and s < len(new) - 1
                                   and new[s].interpolation is not Interpolation.STEP))

    def overlay(self, timeline: Timeline, times: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``q`` (T, N), the timeline's samples at ``times`` [s], with the solved samples of
        every straight segment they fall in (a new array when anything changes); a segment no
        time falls in is not solved."""
        if not self.items_:
            return q
        out = np.array(q, dtype=float)
        for segment, path in self.items_:
            t0, t1 = timeline[segment].departure, timeline[segment + 1].time
            if not ((times >= t0) & (times <= t1)).any():
                continue
            solved = solve_line(timeline, segment, path)
            inside = (times >= solved.times[0]) & (times <= solved.times[-1])
            if inside.any():
                out[inside] = solved.sample(times[inside])
        return out


def time_law(interpolation: Interpolation, u: np.ndarray) -> np.ndarray:
    """The fraction of the line covered at the fraction ``u`` ∈ [0, 1] of the segment's time."""
    u = np.clip(u, 0.0, 1.0)
    return u if interpolation is Interpolation.LINEAR else u * u * (3.0 - 2.0 * u)


class _Line:
    """One segment's line: the goals at any time and the failures, worded."""

    def __init__(self, timeline: Timeline, segment: int, path: LinePath) -> None:
        self.timeline, self.segment, self.effector = timeline, segment, path.effector
        self.t0, self.t1 = timeline[segment].departure, timeline[segment + 1].time
        self.law = timeline[segment].interpolation
        self.turn = path.turn_on(timeline.tree)
        self.chain = ChainJacobian(timeline.tree, path.effector, self.turn.held)
        self.base = base_axis(timeline.tree, path.effector) if self.turn is Turn.PITCH else None
        self.start, self.end = (self.chain.placement(q) for q in
                                timeline.sample_many(np.array([self.t0, self.t1])))
        self.length = float(np.linalg.norm(self.end.point - self.start.point))

    def fraction(self, times: np.ndarray) -> np.ndarray:
        return time_law(self.law, (np.asarray(times) - self.t0) / (self.t1 - self.t0))

    def goals(self, times: np.ndarray) -> Goals:
        """The goals at ``times`` [s]: points on the line, and the turn's directions or frames."""
        a, b = self.start, self.end
        s = self.fraction(times)
        points = a.point + s[:, None] * (b.point - a.point)
        if self.turn is Turn.DIRECTION:
            return Goals(points, directions=np.array([slerp_directions(a.direction, b.direction, f)
                                                      for f in s]))
        if self.turn is Turn.FRAME:
            return Goals(points, frames=np.array([slerp_frames(a.frame, b.frame, f) for f in s]))
        if self.base is not None:
            origin, axis = self.base
            return Goals(points, directions=pitch_directions(points, origin, axis, (a.point, a.direction),
                                                             (b.point, b.direction), s))
        return Goals(points)

    def misses(self, q: np.ndarray, goals: Goals) -> tuple[np.ndarray, np.ndarray]:
        """(distance [m], angle [rad]) from its goal at each pose of ``q`` (K, N)."""
        at = self.chain.placements(q)
        out = np.array([self.chain.errors(Placement(p, d, f), _goal(goals, k))
                        for k, (p, d, f) in enumerate(zip(at.point, at.direction, at.frame))])
        return out[:, 0], out[:, 1]

    def error(self, kind: PathFailure, time: float, what: str, **values: float | str) -> PathError:
        distance = float(self.fraction(np.array([time]))[0]) * self.length
        turn = "" if self.turn is Turn.FREE else f" (turning its {self.turn.value})"
        message = (f"segment {self.segment} (key frames {self.segment}→{self.segment + 1}), straight "
                   f"line of {self.effector}{turn}: {what} at {time:.3f} s, {distance:.4f} m along "
                   f"the {self.length:.4f} m line")
        return PathError(message, segment=self.segment, effector=self.effector, failure=kind,
                         time=time, distance=distance, length=self.length, **values)  # type: ignore[arg-type]

    def unreachable(self, time: float, sample: TrackedSample) -> PathError:
        what = f"leaves the reachable space (the effector stays {sample.residual * 1000:.3g} mm off the line"
        if self.turn is not Turn.FREE:
            what += f" and {math.degrees(sample.angle):.3g}° off its turn"
            if self.turn is not Turn.PITCH and self.followed_with(Turn.PITCH):
                what += ("; turn: pitch can follow it, holding the effector's angle to the arm's plane "
                         "as the base turns")
            elif self.followed_with(Turn.FREE):
                what += "; the point alone can follow the line: turn: free runs it without turning"
        return self.error(PathFailure.UNREACHABLE, time, what + ")", residual=sample.residual,
                          angle=sample.angle)

    def followed_with(self, turn: Turn) -> bool:
        """Whether the same line with ``turn`` can be followed (a hint for a failure, asked
        once: outcomes are kept)."""
        try:
            solve_line(self.timeline, self.segment, LinePath(self.effector, turn))
        except ModelError:  # a PathError, or no base joint for a pitch
            return False
        return True


def _goal(goals: Goals, k: int) -> Goal:
    """Sample ``k``'s goal, for the one-sample solver."""
    return Goal(goals.points[k], None if goals.directions is None else goals.directions[k],
                None if goals.frames is None else goals.frames[k])


def solve_line(timeline: Timeline, segment: int, path: LinePath,
               rate_hz: float = LINE_RATE_HZ) -> SolvedLine:
    """Solve segment ``segment`` of ``timeline`` as a straight line of ``path.effector``.

    Raises :class:`PathError` where the line leaves the reachable space or a joint would
    jump by more than :data:`MAX_STEP` between two samples. The outcome is kept per
    arguments, a failure as well as a solution, so sampling the same timeline again (every
    frame of the editor, every chunk of the player) neither solves nor fails slowly again.
    """
    outcome = _line_outcome(timeline, segment, path, rate_hz)
    if isinstance(outcome, PathError):
        raise outcome.with_traceback(None)  # the kept error, its traceback never growing
    return outcome


@functools.lru_cache(maxsize=64)
def _line_outcome(timeline: Timeline, segment: int, path: LinePath,
                  rate_hz: float) -> SolvedLine | PathError:
    try:
        return _solved_line(timeline, segment, path, rate_hz)
    except PathError as exc:
        return exc.with_traceback(None)  # kept without its frames


def forget_solved_lines() -> None:
    """Drop every kept line outcome (for measuring a cold solve)."""
    _line_outcome.cache_clear()


def _solved_line(timeline: Timeline, segment: int, path: LinePath,
                 rate_hz: float) -> SolvedLine:
    line = _Line(timeline, segment, path)
    tree = timeline.tree
    reach = tree.reach
    tol, solve_tol = LINE_TOLERANCE * reach, SOLVE_TOLERANCE * reach
    bound = np.array([MAX_STEP * (reach if k is JointKind.PRISMATIC else 1.0) for k in tree.kinds])
    count = max(2, int(np.ceil((line.t1 - line.t0) * rate_hz))) + 1
    times = np.linspace(line.t0, line.t1, count)
    refs = timeline.sample_many(times)
    goals = line.goals(times)
    q, converged = solve_batch(line.chain, refs, goals, solve_tol, SOLVE_TOLERANCE)
    if converged.all() and (np.abs(np.diff(q, axis=0)) <= bound).all():
        q[0], q[-1] = refs[0], refs[-1]
        return _refined(line, times, q, tol, solve_tol)
    q[0] = refs[0]  # else sample after sample, each warm from the one before: its verdict holds
    for k in range(1, count):
        warm = q[k - 1] if k == 1 else 2 * q[k - 1] - q[k - 2]  # the previous step, carried on
        sample = solve_sample(line.chain, warm, refs[k], _goal(goals, k), solve_tol, SOLVE_TOLERANCE)
        if sample.residual > tol or sample.angle > LINE_TOLERANCE:
            raise line.unreachable(float(times[k]), sample)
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
    return _refined(line, times, q, tol, solve_tol)


def _refined(line: _Line, times: np.ndarray, q: np.ndarray, tol: float,
             solve_tol: float) -> SolvedLine:
    """The solution with samples added at the midpoints where the interpolation strays."""
    for _ in range(MAX_REFINEMENTS + 1):
        knots = line.misses(q, line.goals(times))
        solved = SolvedLine(times, q, monotone_slopes(times, q), float(knots[0].max()),
                            float(knots[1].max()))
        mids = 0.5 * (times[:-1] + times[1:])
        guess = solved.sample(mids)
        goals = line.goals(mids)
        off, turned = line.misses(guess, goals)
        stray = np.flatnonzero((off > 0.5 * tol) | (turned > 0.5 * LINE_TOLERANCE))
        if not len(stray):
            return SolvedLine(times, q, solved.slopes, max(solved.error, float(off.max())),
                              max(solved.angle, float(turned.max())))
        refs = line.timeline.sample_many(mids[stray])
        extra = np.array([solve_sample(line.chain, guess[i], refs[n], _goal(goals, int(i)), solve_tol,
                                       SOLVE_TOLERANCE).q for n, i in enumerate(stray)])
        order = np.argsort(np.concatenate([times, mids[stray]]), kind="stable")
        times = np.concatenate([times, mids[stray]])[order]
        q = np.concatenate([q, extra])[order]
    i = int(stray[0])  # no curve between the samples stays on the line: the arm whips round
    jump = np.abs(q[i + 1] - q[i])
    j = int(np.argmax(jump))
    step = float(q[i + 1, j] - q[i, j])
    name = line.timeline.tree.names[j]
    raise line.error(PathFailure.DISCONTINUOUS, float(mids[i]),
                     f"{name} would flip, a step of {step:+.3g} within "
                     f"{(times[i + 1] - times[i]) * 1000:.3g} ms that no curve follows on the line",
                     joint=name, step=step, residual=float(off[i]), angle=float(turned[i]))
