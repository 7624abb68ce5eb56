"""Pre-flight check: does a motion fit the arm's joint limits and servo caps?

The motion is sampled on a uniform grid at ``rate_hz`` (the rate a driver streams set
points at), held still one sample before it starts and after it ends; velocity and
acceleration are the finite differences of those samples — what the servos are asked to
do. A velocity jump at a key (linear segments) therefore shows up as an acceleration of
about Δv·rate, and a step as a velocity of about Δq·rate, as it would on the bus.

A sample that is not a finite number (NaN or ±inf position, velocity or acceleration) is the
worst excess there is: it fails the check whether or not the joint has a cap, and is listed
first. The grid is walked in chunks, so a long motion needs little memory; one of more than
:data:`~robopose.motion.bounds.MAX_CHECK_SAMPLES` samples is refused before any is taken.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from robopose.errors import ModelError
from robopose.model import Arm
from robopose.motion.animation import Animation
from robopose.motion.mimic_limits import caps, position_limits
from robopose.motion.preflight_scan import Grid, RunTracker, chunks
from robopose.motion.timeline import Timeline

DEFAULT_RATE_HZ = 100.0
POSITION_TOLERANCE = 1e-9  # [rad or m]
CAP_TOLERANCE = 1e-9  # relative
MAX_EXCESSES = 1000  # listed per kind (finite, non-finite); the rest are counted


class Quantity(str, Enum):
    """What a check compares: position against limits, velocity or acceleration against caps."""

    POSITION = "position"
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"


_RANK = {Quantity.POSITION: 0, Quantity.VELOCITY: 1, Quantity.ACCELERATION: 2}
_SUFFIX = {Quantity.POSITION: "", Quantity.VELOCITY: "/s", Quantity.ACCELERATION: "/s²"}


@dataclass(frozen=True)
class Excess:
    """One stretch of time [``start``, ``end``] s where ``joint`` exceeds a limit or cap.

    ``value`` is the worst sample (signed) at ``time`` [s]; ``limit`` is the cap (positive)
    or the joint limit that was crossed. ``unit`` is the joint's unit (rad or m). A stretch
    of samples that are not finite numbers has ``value`` NaN or ±inf, ``time`` the first grid
    sample at which it is not finite (for a difference: the last sample it takes), and
    ``limit`` the cap (inf without one) or, for a position, the lower limit. ``via`` names the
    follower (mimic joint) whose limit or cap, mapped back through its rule, is the one exceeded.
    """

    joint: str
    quantity: Quantity
    time: float
    start: float
    end: float
    value: float
    limit: float
    unit: str
    via: str | None = None

    @property
    def finite(self) -> bool:
        """False for a stretch of NaN or infinite samples (the worst kind of excess)."""
        return math.isfinite(self.value)

    @property
    def amount(self) -> float:
        """How far past the limit or cap the worst sample is [unit, unit/s or unit/s²]."""
        if not self.finite:
            return math.inf
        if self.quantity is Quantity.POSITION:
            return abs(self.value - self.limit)
        return abs(self.value) - self.limit

    @property
    def ratio(self) -> float:
        """Worst |value| over the cap (velocity and acceleration; > 1)."""
        if not self.finite or self.quantity is Quantity.POSITION:
            return math.inf
        return abs(self.value) / self.limit

    def describe(self) -> str:
        text = self._describe()
        if self.via is None:
            return text
        kind = "limit" if self.quantity is Quantity.POSITION else "cap"
        return f"{text}; the {kind} is its follower {self.via}'s, through the mimic rule"

    def _describe(self) -> str:
        unit = self.unit + _SUFFIX[self.quantity]
        if not self.finite:
            return (f"{self.joint}: {self.quantity.value} is not a finite number ({self.value}) "
                    f"from {self.time:.3f} s ({self.start:.3f}–{self.end:.3f} s)")
        if self.quantity is Quantity.POSITION:
            side = "below lower" if self.value < self.limit else "above upper"
            return (f"{self.joint}: position {self.value:+.4g} {unit} at {self.time:.3f} s is "
                    f"{self.amount:.3g} {unit} {side} limit {self.limit:+.4g} "
                    f"({self.start:.3f}–{self.end:.3f} s)")
        return (f"{self.joint}: {self.quantity.value} {abs(self.value):.4g} {unit} at {self.time:.3f} s "
                f"exceeds the cap {self.limit:.4g} {unit} by {self.amount:.3g} ({_times(self.ratio)}, "
                f"{self.start:.3f}–{self.end:.3f} s)")


@dataclass(frozen=True)
class JointSummary:
    """One joint's range and peaks over the motion; caps are ``None`` where not configured."""

    joint: str
    unit: str
    lowest: float
    highest: float
    lower: float
    upper: float
    peak_velocity: float
    velocity_time: float
    velocity_cap: float | None
    peak_acceleration: float
    acceleration_time: float
    acceleration_cap: float | None


@dataclass(frozen=True)
class PreflightReport:
    """The result of :func:`check`: per-joint summaries, every excess, and warnings."""

    duration: float
    rate_hz: float
    joints: tuple[JointSummary, ...]
    excesses: tuple[Excess, ...]
    warnings: tuple[str, ...] = ()
    omitted: int = 0  # excesses found beyond those listed

    @property
    def ok(self) -> bool:
        """True when nothing exceeds a limit or cap (warnings do not count)."""
        return not self.excesses and not self.omitted

    def for_joint(self, joint: str) -> tuple[Excess, ...]:
        return tuple(e for e in self.excesses if e.joint == joint)

    def format(self) -> str:
        """A human-readable report: a table of joints, then excesses and warnings."""
        lines = [f"pre-flight: {self.duration:.3f} s sampled at {self.rate_hz:g} Hz"]
        width = max((len(j.joint) for j in self.joints), default=5)

        def cap(value: float | None) -> str:
            return "-" if value is None else f"{value:.3g}"

        lines.append(f"  {'joint':<{width}}  {'range':>22}  {'peak vel':>9} / {'cap':<6}  "
                     f"{'peak acc':>9} / {'cap':<6}")
        for j in self.joints:
            lines.append(
                f"  {j.joint:<{width}}  [{_num(j.lowest, '+9.4f')}, {_num(j.highest, '+9.4f')}]  "
                f"{_num(j.peak_velocity, '9.4f')} / {cap(j.velocity_cap):<6}  "
                f"{_num(j.peak_acceleration, '9.3f')} / {cap(j.acceleration_cap):<6}  {j.unit}"
            )
        for w in self.warnings:
            lines.append(f"warning: {w}")
        if self.ok:
            lines.append("ok: every joint stays within its limits and caps")
        else:
            lines.append(f"{len(self.excesses) + self.omitted} excess(es):")
            lines.extend(f"  {e.describe()}" for e in self.excesses)
            if self.omitted:
                lines.append(f"  … and {self.omitted} more not listed")
        return "\n".join(lines)


def _times(ratio: float) -> str:
    """``1.50×``, or ``1.73e+308×`` for a ratio too large for fixed decimals."""
    return f"{ratio:.2f}×" if ratio < 1e5 else f"{ratio:.3g}×"


def _num(x: float, spec: str) -> str:
    """``x`` in ``spec``, or in as many characters with an exponent when too large for it."""
    width = int(spec.lstrip("+").split(".")[0])
    if math.isfinite(x) and abs(x) < 1e5:
        return format(x, spec)
    return format(x, ("+" if spec.startswith("+") else "") + f"{width}.3g")


def _timeline(motion: Timeline | Animation) -> Timeline:
    return motion.timeline if isinstance(motion, Animation) else motion


def check(arm: Arm, motion: Timeline | Animation, rate_hz: float = DEFAULT_RATE_HZ) -> PreflightReport:
    """Check ``motion`` against ``arm``'s joint limits and servo velocity/acceleration caps."""
    timeline = _timeline(motion)
    tree = arm.tree
    if timeline.tree.names != tree.names:
        raise ModelError(
            f"the animation's joints ({', '.join(timeline.tree.names)}) are not the arm's "
            f"({', '.join(tree.names)})"
        )
    duration = timeline.duration
    grid = Grid.over(duration, rate_hz)
    joints = [_JointScan(arm, j, name) for j, name in enumerate(tree.names)]
    with np.errstate(invalid="ignore", over="ignore"):  # non-finite samples are reported
        sample = motion.sample_many if isinstance(motion, Animation) else timeline.sample_many
        for chunk in chunks(grid, sample):
            for scan in joints:
                scan.feed(chunk)

    def clip(x: float) -> float:
        return float(min(max(x, 0.0), duration))

    finite: list[Excess] = []
    broken: list[Excess] = []
    for scan in joints:
        for excess in scan.excesses(grid, clip):
            (finite if excess.finite else broken).append(excess)
    finite.sort(key=lambda e: (e.start, e.joint))
    broken.sort(key=lambda e: (e.time, _RANK[e.quantity], e.joint))
    omitted = max(len(finite) - MAX_EXCESSES, 0) + max(len(broken) - MAX_EXCESSES, 0)
    excesses = broken[:MAX_EXCESSES] + finite[:MAX_EXCESSES]
    warnings = []
    if isinstance(motion, Animation):
        seam = motion.seam_warning()
        if seam:
            warnings.append(seam)
    unset = timeline.unset_joints
    if unset and len(timeline):
        warnings.append(f"no key frame sets {', '.join(unset)}; they stay at the zero pose")
    summaries = tuple(scan.summary(clip) for scan in joints)
    return PreflightReport(duration, float(rate_hz), summaries, tuple(excesses), tuple(warnings),
                           omitted)


class _Peak:
    """The first largest |value| of a series fed in chunks; a NaN counts as the largest."""

    def __init__(self) -> None:
        self.value, self.time = 0.0, 0.0

    def feed(self, values: np.ndarray, times: np.ndarray) -> None:
        if not len(values) or self.value != self.value:
            return
        k = int(np.argmax(values))  # the first NaN, if any
        v = float(values[k])
        if v != v or v > self.value:
            self.value, self.time = v, float(times[k])


class _JointScan:
    """One joint's running summary and excess runs over the chunks of the grid."""

    def __init__(self, arm: Arm, j: int, name: str) -> None:
        tree = arm.tree
        self.j, self.name = j, name
        self.unit = tree.joints[j].kind.unit
        # A follower's limits and caps are checked on its leader, narrowed through the rule
        # (the excess names both); its own samples only feed its summary.
        self.derived = tree.leader_of(name) is not None
        low, high = position_limits(arm, name)
        velocity, acceleration = caps(arm, name)
        self.lo, self.hi = float(tree.lower[j]), float(tree.upper[j])
        self.vcap, self.acap = velocity.value, acceleration.value
        self.via = {"below": low.via, "above": high.via, "vel": velocity.via, "acc": acceleration.via}
        self.lowest, self.highest = math.inf, -math.inf
        self.vpeak, self.apeak = _Peak(), _Peak()
        self.runs = {key: RunTracker() for key in
                     ("below", "above", "vel", "acc", "q!", "vel!", "acc!")}

    def feed(self, c) -> None:
        q, vel, acc = c.q[:, self.j], c.vel[:, self.j], c.acc[:, self.j]
        self.lowest = float(np.minimum(self.lowest, q.min()))  # NaN propagates
        self.highest = float(np.maximum(self.highest, q.max()))
        av, aa = np.abs(vel), np.abs(acc)
        self.vpeak.feed(av, c.t_vel)
        self.apeak.feed(aa, c.t_acc)
        if self.derived:
            return
        fq, fv, fa = np.isfinite(q), np.isfinite(vel), np.isfinite(acc)
        runs = self.runs
        runs["below"].feed(c.g0, fq & (q < self.lo - POSITION_TOLERANCE), self.lo - q, q)
        runs["above"].feed(c.g0, fq & (q > self.hi + POSITION_TOLERANCE), q - self.hi, q)
        if self.vcap is not None:
            runs["vel"].feed(c.vel_start, fv & (av > self.vcap * (1 + CAP_TOLERANCE)), av, vel)
        if self.acap is not None:
            runs["acc"].feed(c.acc_start, fa & (aa > self.acap * (1 + CAP_TOLERANCE)), aa, acc)
        # Non-finite runs: the score is 0 everywhere, so the worst is the first sample.
        runs["q!"].feed(c.g0, ~fq, np.zeros(len(q)), q)
        runs["vel!"].feed(c.vel_start, ~fv, np.zeros(len(vel)), vel)
        runs["acc!"].feed(c.acc_start, ~fa, np.zeros(len(acc)), acc)

    def excesses(self, grid: Grid, clip) -> list[Excess]:
        out = []
        kinds = (("below", Quantity.POSITION, self.lo, 0, 0), ("above", Quantity.POSITION, self.hi, 0, 0),
                 ("vel", Quantity.VELOCITY, self.vcap, 1, 0), ("acc", Quantity.ACCELERATION, self.acap, 2, 1),
                 ("q!", Quantity.POSITION, self.lo, 0, 0),
                 ("vel!", Quantity.VELOCITY, math.inf if self.vcap is None else self.vcap, 1, 0),
                 ("acc!", Quantity.ACCELERATION, math.inf if self.acap is None else self.acap, 2, 1))
        for key, quantity, limit, span, centre in kinds:
            for a, b, w, value in self.runs[key].finish():
                if key.endswith("!"):  # the first sample at which it is not finite
                    at = grid.time(w + span)
                elif quantity is Quantity.POSITION:
                    at = grid.time(w)
                elif quantity is Quantity.VELOCITY:
                    at = 0.5 * (grid.time(w) + grid.time(w + 1))
                else:
                    at = grid.time(w + centre)
                out.append(Excess(self.name, quantity, clip(at), clip(grid.time(a)),
                                  clip(grid.time(b + span)), value,
                                  math.inf if limit is None else float(limit), self.unit,
                                  self.via.get(key)))
        return out

    def summary(self, clip) -> JointSummary:
        return JointSummary(self.name, self.unit, self.lowest, self.highest, self.lo, self.hi,
                            self.vpeak.value, clip(self.vpeak.time), self.vcap,
                            self.apeak.value, clip(self.apeak.time), self.acap)
