"""Automatic retime: stretch only the segments where a motion exceeds a servo cap."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robopose.errors import ModelError
from robopose.model import Arm
from robopose.motion.animation import Animation
from robopose.motion.interpolation import CONST, derivatives
from robopose.motion.preflight import DEFAULT_RATE_HZ, Excess, PreflightReport, Quantity, check
from robopose.motion.retime_markers import moved_markers
from robopose.motion.timeline import Timeline

# A segment whose own curve comes this close to the cap near an excess is its cause
# (finite differences and the curve's derivative differ slightly).
OWN_SHARE = 0.95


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

    ``report.excesses`` lists what a retime cannot fix: joint-limit violations, jumps of
    step segments (stretching time does not change a position or a jump), samples that are
    not finite numbers, and excesses that would need a timeline longer than the longest.
    """

    timeline: Timeline
    report: PreflightReport
    stretched: tuple[Stretch, ...]

    @property
    def ok(self) -> bool:
        return self.report.ok

    def applied_to(self, animation: Animation) -> Animation:
        """``animation`` over the retimed timeline, its markers moved with the stretched
        motion (a marker on a key stays on it; :mod:`robopose.motion.retime_markers`)."""
        return animation.with_timeline(self.timeline).with_markers(
            moved_markers(animation.timeline, self.timeline, animation.markers))


def segments_for(timeline: Timeline, excess: Excess, step: float) -> set[int]:
    """Timeline segments whose stretching slows ``excess`` down.

    ``step`` [s] is the check's sample spacing. The candidates are the joint's motion
    segments (holds and steps excluded) within one step of the worst sample. Those whose own
    curve reaches the cap there are the cause; when none does, the excess comes from where
    they meet (a corner between linear segments), and all candidates share it.
    """
    if excess.quantity is Quantity.POSITION:
        return set()
    track = timeline.tracks.tracks[timeline.tree.index(excess.joint)]
    lo, hi = excess.time - step, excess.time + step
    candidates = [s for s in range(track.knots - 1)
                  if track.times[s] < hi and track.times[s + 1] > lo and track.shapes[s] != CONST]
    which = 0 if excess.quantity is Quantity.VELOCITY else 1
    own = []
    for s in candidates:
        t0, t1 = float(track.times[s]), float(track.times[s + 1])
        tau = np.linspace(max(lo, t0), min(hi, t1), 9) - t0
        peak = float(np.max(np.abs(derivatives(track.coeffs[s], tau)[which]))) * track.scale
        if peak >= OWN_SHARE * excess.limit:
            own.append(s)
    out: set[int] = set()
    for s in own or candidates:
        out.update(range(int(track.first_key[s]), int(track.last_key[s])))
    return out


def retime(arm: Arm, motion: Timeline | Animation, rate_hz: float = DEFAULT_RATE_HZ,
           margin: float = 1.02, max_rounds: int = 60) -> RetimeResult:
    """Stretch the offending segments until the motion fits the arm's caps.

    Each round checks the motion and lengthens every segment an excess runs through: by the
    velocity ratio, or the square root of the acceleration ratio (acceleration falls with
    the square of a stretch), times ``margin``. Key poses, interpolations, holds and the
    durations of segments that never exceeded a cap are left exactly as they were; key
    tangent slopes are scaled with their segments, so a stretched segment keeps its shape.
    """
    timeline = motion.timeline if isinstance(motion, Animation) else motion
    original = list(timeline.segment_durations)
    durations = list(original)
    current = timeline
    report = check(arm, current, rate_hz)
    step = 1.0 / rate_hz
    for _ in range(max_rounds):
        factors: dict[int, float] = {}
        for excess in report.excesses:
            if excess.quantity is Quantity.POSITION or not math.isfinite(excess.ratio):
                continue  # time cannot fix a position, nor a sample that is not a number
            ratio = excess.ratio if excess.quantity is Quantity.VELOCITY else math.sqrt(excess.ratio)
            for segment in segments_for(current, excess, step):
                factors[segment] = max(factors.get(segment, 1.0), ratio * margin)
        if not factors:
            break
        longer = list(durations)
        for segment, factor in factors.items():
            longer[segment] *= factor
        try:
            candidate = timeline.with_segment_durations(longer, keep_shapes=True)
            candidate_report = check(arm, candidate, rate_hz)
        except ModelError:
            break  # longer than a timeline (or its check) may be: the rest stays in the report
        current, report, durations = candidate, candidate_report, longer
    stretched = tuple(Stretch(i, a, b) for i, (a, b) in enumerate(zip(original, durations)) if a != b)
    if isinstance(motion, Animation):
        report = check(arm, motion.with_timeline(current), rate_hz)
    return RetimeResult(current, report, stretched)
