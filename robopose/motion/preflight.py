"""Pre-flight check: does a motion fit the arm's joint limits and servo caps?

The motion is sampled on a uniform grid at ``rate_hz`` (the rate a driver streams set
points at), held still one sample before it starts and after it ends; velocity and
acceleration are the finite differences of those samples — what the servos are asked to
do. A velocity jump at a key (linear segments) therefore shows up as an acceleration of
about Δv·rate, and a step as a velocity of about Δq·rate, as it would on the bus.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from robopose.errors import ModelError
from robopose.model import Arm
from robopose.motion.animation import Animation
from robopose.motion.timeline import Timeline

DEFAULT_RATE_HZ = 100.0
POSITION_TOLERANCE = 1e-9  # [rad or m]
CAP_TOLERANCE = 1e-9  # relative


class Quantity(str, Enum):
    """What a check compares: position against limits, velocity or acceleration against caps."""

    POSITION = "position"
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"


_SUFFIX = {Quantity.POSITION: "", Quantity.VELOCITY: "/s", Quantity.ACCELERATION: "/s²"}


@dataclass(frozen=True)
class Excess:
    """One stretch of time [``start``, ``end``] s where ``joint`` exceeds a limit or cap.

    ``value`` is the worst sample (signed) at ``time`` [s]; ``limit`` is the cap (positive)
    or the joint limit that was crossed. ``unit`` is the joint's unit (rad or m).
    """

    joint: str
    quantity: Quantity
    time: float
    start: float
    end: float
    value: float
    limit: float
    unit: str

    @property
    def amount(self) -> float:
        """How far past the limit or cap the worst sample is [unit, unit/s or unit/s²]."""
        if self.quantity is Quantity.POSITION:
            return abs(self.value - self.limit)
        return abs(self.value) - self.limit

    @property
    def ratio(self) -> float:
        """Worst |value| over the cap (velocity and acceleration; > 1)."""
        return abs(self.value) / self.limit if self.quantity is not Quantity.POSITION else math.inf

    def describe(self) -> str:
        unit = self.unit + _SUFFIX[self.quantity]
        if self.quantity is Quantity.POSITION:
            side = "below lower" if self.value < self.limit else "above upper"
            return (f"{self.joint}: position {self.value:+.4g} {unit} at {self.time:.3f} s is "
                    f"{self.amount:.3g} {unit} {side} limit {self.limit:+.4g} "
                    f"({self.start:.3f}–{self.end:.3f} s)")
        return (f"{self.joint}: {self.quantity.value} {abs(self.value):.4g} {unit} at {self.time:.3f} s "
                f"exceeds the cap {self.limit:.4g} {unit} by {self.amount:.3g} ({self.ratio:.2f}×, "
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

    @property
    def ok(self) -> bool:
        """True when nothing exceeds a limit or cap (warnings do not count)."""
        return not self.excesses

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
                f"  {j.joint:<{width}}  [{j.lowest:+9.4f}, {j.highest:+9.4f}]  "
                f"{j.peak_velocity:9.4f} / {cap(j.velocity_cap):<6}  "
                f"{j.peak_acceleration:9.3f} / {cap(j.acceleration_cap):<6}  {j.unit}"
            )
        for w in self.warnings:
            lines.append(f"warning: {w}")
        if self.ok:
            lines.append("ok: every joint stays within its limits and caps")
        else:
            lines.append(f"{len(self.excesses)} excess(es):")
            lines.extend(f"  {e.describe()}" for e in self.excesses)
        return "\n".join(lines)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True in ``mask``."""
    edges = np.diff(mask.astype(np.int8), prepend=0, append=0)
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1))


def _timeline(motion: Timeline | Animation) -> Timeline:
    return motion.timeline if isinstance(motion, Animation) else motion


def grid(duration: float, rate_hz: float) -> np.ndarray:
    """Sample times covering [0, duration] at spacing ≤ 1/rate_hz, padded one step each side."""
    if not (math.isfinite(rate_hz) and rate_hz > 0):
        raise ModelError(f"check rate must be a positive number of Hz, got {rate_hz!r}")
    steps = max(math.ceil(duration * rate_hz - 1e-9), 1)
    dt = duration / steps if duration > 0 else 1.0 / rate_hz
    return (np.arange(-1, steps + 2) * dt) if duration > 0 else np.array([-dt, 0.0, dt])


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
    t = grid(duration, rate_hz)
    q = timeline.sample_many(t)
    dt = np.diff(t)
    vel = np.diff(q, axis=0) / dt[:, None]
    acc = np.diff(vel, axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
    t_vel = 0.5 * (t[1:] + t[:-1])
    t_acc = t[1:-1]

    def clip(x: float) -> float:
        return float(min(max(x, 0.0), duration))

    joints: list[JointSummary] = []
    excesses: list[Excess] = []
    for j, name in enumerate(tree.names):
        unit = tree.joints[j].kind.unit
        lo, hi = float(tree.lower[j]), float(tree.upper[j])
        servo = arm.servo(name)
        vcap = servo.velocity_cap if servo is not None else None
        acap = servo.max_acceleration if servo is not None else None
        qj, vj, aj = q[:, j], np.abs(vel[:, j]), np.abs(acc[:, j])
        iv, ia = int(np.argmax(vj)), int(np.argmax(aj))
        joints.append(JointSummary(name, unit, float(qj.min()), float(qj.max()), lo, hi,
                                   float(vj[iv]), clip(t_vel[iv]), vcap,
                                   float(aj[ia]), clip(t_acc[ia]), acap))
        for mask, limit in ((qj < lo - POSITION_TOLERANCE, lo), (qj > hi + POSITION_TOLERANCE, hi)):
            for a, b in _runs(mask):
                w = a + int(np.argmax(np.abs(qj[a:b + 1] - limit)))
                excesses.append(Excess(name, Quantity.POSITION, clip(t[w]), clip(t[a]), clip(t[b]),
                                       float(qj[w]), limit, unit))
        for quantity, values, signed, times, cap, span in (
            (Quantity.VELOCITY, vj, vel[:, j], t_vel, vcap, 1),
            (Quantity.ACCELERATION, aj, acc[:, j], t_acc, acap, 2),
        ):
            if cap is None:
                continue
            for a, b in _runs(values > cap * (1 + CAP_TOLERANCE)):
                w = a + int(np.argmax(values[a:b + 1]))
                excesses.append(Excess(name, quantity, clip(times[w]), clip(t[a]), clip(t[b + span]),
                                       float(signed[w]), float(cap), unit))
    warnings = []
    if isinstance(motion, Animation):
        seam = motion.seam_warning()
        if seam:
            warnings.append(seam)
    unset = timeline.unset_joints
    if unset and len(timeline):
        warnings.append(f"no key frame sets {', '.join(unset)}; they stay at the zero pose")
    excesses.sort(key=lambda e: (e.start, e.joint))
    return PreflightReport(duration, float(rate_hz), tuple(joints), tuple(excesses), tuple(warnings))
