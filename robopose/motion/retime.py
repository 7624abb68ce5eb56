"""Automatic retime: stretch only the segments where a motion exceeds a servo cap."""

from __future__ import annotations

import math
from dataclasses import dataclass

from robopose.model import Arm
from robopose.motion.animation import Animation
from robopose.motion.interpolation import CONST
from robopose.motion.preflight import DEFAULT_RATE_HZ, Excess, PreflightReport, Quantity, check
from robopose.motion.timeline import Timeline


@dataclass(frozen=True)
class Stretch:
    """Segment ``segment`` (from key frame ``segment`` to the next) now lasts ``new`` [s]
    instead of ``old`` [s]."""

    segment: int
    old: float
    new: float

    @property
    def factor(self) -> float:
        return self.new / self.old


@dataclass(frozen=True)
class RetimeResult:
    """The retimed timeline, its pre-flight report, and what was changed.

    ``report.excesses`` lists what a retime cannot fix: joint-limit violations and jumps of
    step segments (stretching time does not change a position or a jump).
    """

    timeline: Timeline
    report: PreflightReport
    stretched: tuple[Stretch, ...]

    @property
    def ok(self) -> bool:
        return self.report.ok


def segments_for(timeline: Timeline, excess: Excess, slack: float = 0.0) -> set[int]:
    """Timeline segments whose stretching slows ``excess`` down: the motion segments of the
    joint's track that overlap the excess (holds and steps excluded)."""
    if excess.quantity is Quantity.POSITION:
        return set()
    track = timeline.tracks.tracks[timeline.tree.index(excess.joint)]
    out: set[int] = set()
    start, end = excess.start - slack, excess.end + slack
    for s in range(track.knots - 1):
        if track.times[s] <= end and track.times[s + 1] >= start and track.shapes[s] != CONST:
            out.update(range(int(track.first_key[s]), int(track.last_key[s])))
    return out


def retime(arm: Arm, motion: Timeline | Animation, rate_hz: float = DEFAULT_RATE_HZ,
           margin: float = 1.02, max_rounds: int = 60) -> RetimeResult:
    """Stretch the offending segments until the motion fits the arm's caps.

    Each round checks the motion and lengthens every segment an excess runs through: by the
    velocity ratio, or the square root of the acceleration ratio (acceleration falls with
    the square of a stretch), times ``margin``. Key poses, interpolations, holds and the
    durations of segments that never exceeded a cap are left exactly as they were.
    """
    timeline = motion.timeline if isinstance(motion, Animation) else motion
    original = list(timeline.segment_durations)
    durations = list(original)
    current = timeline
    report = check(arm, current, rate_hz)
    slack = 1.0 / rate_hz
    for _ in range(max_rounds):
        factors: dict[int, float] = {}
        for excess in report.excesses:
            if excess.quantity is Quantity.POSITION:
                continue
            ratio = excess.ratio if excess.quantity is Quantity.VELOCITY else math.sqrt(excess.ratio)
            for segment in segments_for(current, excess, slack):
                factors[segment] = max(factors.get(segment, 1.0), ratio * margin)
        if not factors:
            break
        for segment, factor in factors.items():
            durations[segment] *= factor
        current = timeline.with_segment_durations(durations)
        report = check(arm, current, rate_hz)
    stretched = tuple(Stretch(i, a, b) for i, (a, b) in enumerate(zip(original, durations)) if a != b)
    if isinstance(motion, Animation):
        report = check(arm, motion.with_timeline(current), rate_hz)
    return RetimeResult(current, report, stretched)
