"""Before a run moves anything: does any part of what :func:`~robopose.drivers.player.play` or
:func:`~robopose.drivers.player.move_to` will command collide?

Every part is checked with the pre-flight's check (:func:`robopose.motion.collision_check.
check_collisions`: every tick at the stream's rate and, by the motion bound, between ticks): the
soft start from the measured pose to the first frame, the animation, a repeating animation's
seam (its last frame back to its first, along the straight joint path the stream chases), the
soft stop from the last frame to the exit pose, and a move's planned path. A contact where the
path starts — the arm already stands in it, e.g. resting on the table — is allowed as long as
the path leaves it without going deeper first and does not touch again: the stream's guard never
lets it go deeper, so such a path would be held in contact.
"""

from __future__ import annotations

import numpy as np

from robopose.drivers.collision_guard import CollisionGuard
from robopose.drivers.stream_types import StreamState
from robopose.model import Arm, Pose
from robopose.motion import Animation, Transition
from robopose.motion.collision_check import check_collisions

SEAM_TOLERANCE = 1e-9  # [rad or m] a seam this small is no motion
DEEPER_TOLERANCE = 1e-4  # [m] a way out of contact this much deeper than the start still counts


class _Line:
    """The straight joint path from ``a`` to ``b`` over ``duration`` [s], as a timeline."""

    def __init__(self, a: np.ndarray, b: np.ndarray, duration: float) -> None:
        self.a, self.b, self.duration = a, b, duration

    def sample_many(self, times) -> np.ndarray:
        s = np.clip(np.asarray(times, dtype=float) / max(self.duration, 1e-12), 0.0, 1.0)
        return self.a[None, :] + (self.b - self.a)[None, :] * s[:, None]


class _AsCommanded:
    """``motion`` as the stream will command it: inside the joint limits (the limiter clamps
    there), a value that is not finite taken at the limit it points to or, for NaN, at the
    lower one (the stream refuses such a sample when it comes; the guard checks each tick)."""

    def __init__(self, motion, lower: np.ndarray, upper: np.ndarray) -> None:
        self.motion, self.lower, self.upper = motion, lower, upper
        self.duration = motion.duration

    def sample_many(self, times) -> np.ndarray:
        q = np.asarray(self.motion.sample_many(times), dtype=float)
        q = np.where(np.isnan(q), self.lower, q)
        return np.minimum(np.maximum(q, self.lower), self.upper)


def _first_contact(arm: Arm, guard: CollisionGuard, what: str, path, rate_hz: float,
                   from_contact: bool) -> str | None:
    """The first contact of ``path`` as one line naming ``what``, time, pair and depth."""
    tree = arm.tree
    # An animation is sampled as a whole, so its straight-line segments are checked as played.
    # check_collisions reads only .duration and .sample_many(times) of what it is given, though
    # it is annotated with the two motion types; _AsCommanded has both.
    report = check_collisions(arm, _AsCommanded(path, tree.lower, tree.upper),  # type: ignore[arg-type]
                              rate_hz, guard.margin, guard.checker)
    for span in report.spans:
        if from_contact and span.start == 0.0 and span.end < report.duration:
            # It stands in contact now and the path leads out: the guard lets it, but never
            # deeper than it stands, so a way out that first goes deeper would be held there.
            here = float(guard.checker.clearance(path.sample_many([0.0])[0])) - guard.margin
            if span.contact.distance - guard.margin >= here - DEEPER_TOLERANCE:
                continue
            c = span.contact
            return (f"{what}: the arm stands in contact ({-here * 1000:.1f} mm too close) and the "
                    f"way out goes deeper first ({c.first} on {c.second}: {c.describe()} at "
                    f"{span.time:.3f} s); move it clear by hand, or choose a goal it leaves "
                    f"contact towards")
        return f"{what}: {span.describe()}"
    return None


def _seam_duration(a: np.ndarray, b: np.ndarray, caps: np.ndarray, rate_hz: float) -> float:
    """How long the chase from ``a`` to ``b`` takes at the velocity ``caps`` [unit/s, full
    pose order; inf for a joint without a servo] [s], at least one tick."""
    return max(float(np.max(np.abs(b - a) / caps, initial=0.0)), 1.0 / rate_hz)


def check_play(arm: Arm, guard: CollisionGuard, animation: Animation, start: Transition,
               stop: Transition | None, rate_hz: float, caps: np.ndarray) -> str | None:
    """The first contact of a run of ``animation`` (soft ``start``, the animation, its seam
    when it repeats, chased at the velocity ``caps`` [unit/s, full pose order], the soft
    ``stop``), or ``None`` when the whole run is clear."""
    found = _first_contact(arm, guard, "soft start", start, rate_hz, from_contact=True)
    found = found or _first_contact(arm, guard, "animation", animation, rate_hz, False)
    if found is None and animation.loop.repeats:
        last, first = animation.last_pose.q, animation.first_pose.q
        if np.abs(last - first).max(initial=0.0) > SEAM_TOLERANCE:
            seam = _Line(last, first, _seam_duration(last, first, caps, rate_hz))
            found = _first_contact(arm, guard, "loop seam (last frame back to the first)", seam,
                                   rate_hz, False)
    if found is None and stop is not None:
        found = _first_contact(arm, guard, "soft stop", stop, rate_hz, False)
    return found


def check_move(arm: Arm, guard: CollisionGuard, plan: Transition, rate_hz: float) -> str | None:
    """The first contact of a move's planned path, or ``None``."""
    return _first_contact(arm, guard, "move", plan, rate_hz, from_contact=True)


def full_caps(streamer) -> np.ndarray:
    """The stream's velocity caps in full pose order [unit/s]; inf for joints without a servo."""
    link = streamer.link
    caps = np.full(len(link.arm.tree), np.inf)
    caps[link.indices] = streamer.limiter.velocity_cap
    return caps


def measured_before_start(streamer, base: Pose) -> Pose:
    """Where the arm stands before the run takes it over: the stream's measured pose when it is
    streaming already, else one reading (torque stays as it is)."""
    if streamer.state is StreamState.STREAMING:
        return streamer.measured()
    return streamer.link.read_pose(base).clip(streamer.link.arm.tree)
