"""Following a wanted pose, one tick at a time: the soft start, the step rule and the stop.

A :class:`LiveFollower` is what the editor's live mode and the player both drive. The caller
says where the arm should be (:meth:`LiveFollower.target`) and calls :meth:`LiveFollower.tick`
at its own pace — once per frame in the editor, once per paced deadline in the player. The
follower

- starts without a jump (:meth:`LiveFollower.start`: torque on at the measured pose, through a
  :class:`~robopose.drivers.streamer.Streamer`) and brings the arm from the measured pose to the
  wanted one along a move planned within the caps (:func:`robopose.motion.plan_transition`,
  scaled by ``transition_speed``): the *soft start*. Its time runs on ticks, at most one nominal
  period a tick, so a slow frame or a late tick slows it rather than skipping part of it;
- when the soft start ends while the wanted pose is more than one capped step away from the
  last goal (it moved meanwhile: an edit, a scrub), plans another soft start from there rather
  than letting the step cap bend the path (the step rule is the limiter's,
  :meth:`~robopose.drivers.safety.CommandLimiter.within_step`); not while the collision guard
  holds the arm, and not for the player (``replan``), whose target stands still: its soft
  start goes on past the plan's end, the limiter chasing the target at the caps, until the arm
  is within a step of it (a hold or a clamp on the way leaves it behind the plan);
- gives up when the collision guard has held the arm short of the wanted pose for
  ``give_up_after`` seconds on end (the player's runs: a move whose way on collides must end,
  not wait forever), raising :class:`~robopose.errors.CollisionHeld` with the arm held; the
  editor's live mode (``None``) holds as long as it takes the user to move the target;
- sends every goal through the streamer, so each one is clamped to the limits and the step cap,
  checked against collisions, checked on the wire, and read back with the fault checks; a fault
  holds the arm and is raised from :meth:`tick`;
- has one way to stop, :meth:`LiveFollower.stop`: safe from any thread, idempotent, in every
  phase (before a start, during the soft start, while following, after a fault or a lost
  port). The servos hold their present position, and go limp only when ``end`` says so.

:func:`open_live_follower` opens and checks the arm on a port and returns a follower that owns
the link; it is the factory the command line hands the editor, so the editor never builds a
bus itself (:class:`LiveFollowerFactory`).
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from robopose.drivers.bus import DynamixelBus
from robopose.drivers.collision_guard import CollisionStop
from robopose.drivers.link import ArmLink
from robopose.drivers.pacing import Clock, MonotonicClock
from robopose.drivers.stream_types import EndAction, StreamOptions, StreamReport, StreamState
from robopose.drivers.streamer import Streamer
from robopose.errors import BusError, CollisionHeld, ServoMismatch
from robopose.model import Arm, Pose
from robopose.motion import Transition, plan_transition

__all__ = ["FollowOptions", "LiveFollower", "LiveFollowerFactory", "open_live_follower"]

SETTLE_SLACK = 1e-9  # [s] a soft start counts as over this close to its end (sums of periods)
PLAYER_GIVE_UP_S = 2.0  # [s] a player's run ends after the guard held the arm this long on end


@dataclass(frozen=True)
class FollowOptions:
    """``stream`` configures the streamer of each start (its ``rate_hz`` [Hz] is the nominal
    tick rate: the editor's frame rate, the player's control rate); ``transition_speed`` ∈
    (0, 1] scales the caps for the soft start; ``end`` is what the servos do once stopped;
    ``give_up_after`` [s] is how long the collision guard may hold the arm short of the wanted
    pose, on end, before :meth:`LiveFollower.tick` raises
    :class:`~robopose.errors.CollisionHeld` (``None``: hold as long as it takes)."""

    stream: StreamOptions = field(default_factory=StreamOptions)
    transition_speed: float = 0.5
    end: EndAction = EndAction.HOLD
    give_up_after: float | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.transition_speed) and 0.0 < self.transition_speed <= 1.0):
            raise ValueError(f"transition_speed must be in (0, 1], got {self.transition_speed!r}")
        if self.give_up_after is not None and not (math.isfinite(self.give_up_after)
                                                   and self.give_up_after > 0.0):
            raise ValueError(f"give_up_after must be a positive number of seconds or None, "
                             f"got {self.give_up_after!r}")


class LiveFollower:
    """Follows a wanted pose on ``link`` (connected) one :meth:`tick` at a time (see the module
    docstring). ``clock`` is the driver's clock (the wall clock unless a test runs the simulated
    bus in virtual time); ``owns_link`` makes :meth:`close` close the link's port too.

    Typical use (the editor's live mode; the player does the same with paced deadlines)::

        follower = open_live_follower(arm, "/dev/ttyUSB0", options=FollowOptions(
            StreamOptions(rate_hz=60)))
        follower.start(pose, now)          # torque on without a jump; the soft start begins
        while live:
            follower.target(pose)          # what the screen shows now
            follower.tick(now)             # one goal out, the arm read back
            ghost = follower.measured()    # draw it; follower.settling: still soft-starting
        follower.stop()                    # hold where it is (any thread, any time, twice is fine)
        follower.close()                   # stop, then close the port
    """

    def __init__(self, link: ArmLink, options: FollowOptions | None = None,
                 clock: Clock | None = None, *, owns_link: bool = False) -> None:
        self.link = link
        self.options = options or FollowOptions()
        self.clock = clock or MonotonicClock()
        self.owns_link = owns_link
        self._streamer: Streamer | None = None
        self._reuse = False  # around a given streamer (the player's): never replaced
        self.replan = True  # a soft start that ends short of a moved target plans another
        self._lock = threading.RLock()
        self._wanted: Pose | np.ndarray | None = None
        self._soft: Transition | None = None
        self._soft_t: float | None = None  # [s] into the soft start; None before its first tick
        self._last: float | None = None  # [s] the caller's time of the last tick
        self._held_for = 0.0  # [s] of ticks, on end, the collision guard held the arm
        self.soft_starts = 0  # soft starts planned since construction

    @classmethod
    def around(cls, streamer: Streamer, transition_speed: float = 0.5,
               end: EndAction = EndAction.HOLD,
               give_up_after: float | None = PLAYER_GIVE_UP_S) -> LiveFollower:
        """A follower that drives ``streamer`` as it is (the player's): :meth:`start` starts
        that streamer, so a stop requested on it before the run is never undone."""
        follower = cls(streamer.link, FollowOptions(streamer.options, transition_speed, end,
                                                    give_up_after), streamer.clock)
        follower._streamer, follower._reuse = streamer, True
        follower.replan = False  # the player's target stands still during its soft start
        return follower

    # ------------------------------------------------------------------ state
    @property
    def streamer(self) -> Streamer | None:
        """The streamer of the current (or last) start; ``None`` before the first."""
        return self._streamer

    @property
    def period(self) -> float:
        """One nominal tick [s]: the step cap is the velocity cap times this."""
        return 1.0 / self.options.stream.rate_hz

    @property
    def following(self) -> bool:
        """Whether the arm is under the follower's control (started, not stopped or faulted)."""
        streamer = self._streamer
        return streamer is not None and streamer.state is StreamState.STREAMING

    @property
    def settling(self) -> bool:
        """Whether a soft start is bringing the arm to the wanted pose."""
        return self.following and self._soft is not None

    @property
    def soft_start(self) -> Transition | None:
        """The soft start under way, if any."""
        return self._soft

    def measured(self) -> Pose:
        """The last measured pose (joints without a servo from the wanted pose)."""
        return self._started().measured()

    def commanded(self) -> Pose:
        """The last goal pose sent."""
        return self._started().commanded()

    def report(self) -> StreamReport:
        """The streamer's counters (ticks, clamps, retries, tracking)."""
        return self._started().report()

    @property
    def collision_stop(self) -> CollisionStop | None:
        """Why the arm holds short of the wanted pose (``None``: it follows, or no guard)."""
        return self._streamer.collision_stop if self._streamer is not None else None

    def _started(self) -> Streamer:
        if self._streamer is None:
            raise BusError("the follower was not started; start() it first")
        return self._streamer

    # ------------------------------------------------------------------ following
    def start(self, pose: Pose, now: float | None = None) -> Pose:
        """Torque on without a jump and plan the soft start from the measured pose to ``pose``
        (the joints without a servo come from it); returns the measured pose. ``now`` [s] is
        the caller's time (default: the driver clock). Already following: just a new target.

        Each start of a follower of its own takes a fresh streamer, so an earlier stop does
        not refuse a deliberate new start; one :meth:`around` a streamer raises
        :class:`~robopose.errors.StopRequested` (nothing sent) when a stop was requested."""
        with self._lock:
            if self.following:
                self.target(pose)
                return self.measured()
            if self._streamer is None or not self._reuse:
                self._streamer = Streamer(self.link, self.options.stream, self.clock)
            present = self._streamer.start(base=pose)
            self._wanted = pose
            self._last = self.clock.now() if now is None else now
            self._held_for = 0.0
            self._plan(present, pose)
            return present

    def target(self, pose: Pose | np.ndarray) -> None:
        """The pose to follow from the next tick on: a full pose, or values in link order
        [rad or m]."""
        self._wanted = pose

    def tick(self, now: float | None = None) -> bool:
        """One tick: the soft start's next pose, or the wanted one, clamped and sent, the arm
        read back. ``now`` [s] is the caller's time (default: the driver clock). ``False``
        (nothing sent) once the follower was stopped, from this thread or another. Raises the
        streamer's :class:`~robopose.errors.BusError` after it held the arm."""
        with self._lock:
            streamer = self._streamer
            if streamer is None or streamer.state is StreamState.STOPPED or self._wanted is None:
                return False
            now = self.clock.now() if now is None else now
            last = now if self._last is None else self._last
            step = min(max(now - last, 0.0), self.period)
            self._last = now
            goal: Pose | np.ndarray = self._wanted
            if self._soft is not None:
                goal = self._soft_target(streamer, step)
            sent = streamer.try_command(goal)
            self._count_hold(streamer, step)
            return sent

    def _count_hold(self, streamer: Streamer, step: float) -> None:
        """Add this tick to the time the guard has held the arm on end; give up past the limit
        (the streamer keeps holding; the caller's stop makes it final)."""
        stop = streamer.collision_stop
        if stop is None:
            self._held_for = 0.0
            return
        self._held_for += step
        limit = self.options.give_up_after
        if limit is not None and self._held_for >= limit - SETTLE_SLACK:
            raise CollisionHeld(stop.describe(), self._held_for)

    def _soft_target(self, streamer: Streamer, step: float) -> Pose | np.ndarray:
        """The soft start's pose for this tick (its first tick at 0 s); when it ends short of a
        wanted pose that moved on, another soft start from the last goal sent."""
        soft = self._soft
        assert soft is not None and self._wanted is not None
        t = 0.0 if self._soft_t is None else self._soft_t + step
        self._soft_t = t
        if t >= soft.duration - SETTLE_SLACK:
            wanted = np.clip(self._wanted_values(streamer), self.link.lower(), self.link.upper())
            sent = streamer.commanded().q[self.link.indices]
            if streamer.limiter.within_step(wanted, sent, self.period):
                self._soft = None
                return self._wanted
            if not self.replan:  # the player's target stands still: chase it at the caps
                return self._wanted
            # Another soft start only helps a target that moved on; one the collision guard
            # holds the arm short of is said by collision_stop and would never be reached.
            if streamer.collision_stop is not None:
                self._soft = None
                return self._wanted
            soft = self._plan(streamer.commanded(), self._wanted_pose(streamer))
            self._soft_t = t = 0.0
        return soft.sample(t) if t < soft.duration - SETTLE_SLACK else soft.goal

    def _plan(self, start: Pose, goal: Pose) -> Transition:
        arm = self.link.arm
        self._soft = plan_transition(arm, start, goal.clip(arm.tree),
                                     speed_fraction=self.options.transition_speed)
        self._soft_t = None
        self.soft_starts += 1
        return self._soft

    def _wanted_pose(self, streamer: Streamer) -> Pose:
        wanted = self._wanted
        if isinstance(wanted, Pose):
            return wanted
        return self.link.pose_from(np.asarray(wanted, float), streamer.commanded())

    def _wanted_values(self, streamer: Streamer) -> np.ndarray:
        wanted = self._wanted
        if isinstance(wanted, Pose):
            return wanted.q[self.link.indices]
        return np.asarray(wanted, float)

    # ------------------------------------------------------------------ stopping
    def request_stop(self) -> None:
        """Ask the loop driving this follower to stop softly (safe from any thread; the player
        brakes and blends to its exit pose). A no-op before the first start."""
        if self._streamer is not None:
            self._streamer.request_stop()

    def stop(self, end: EndAction | None = None) -> BusError | None:
        """The one stop: every servo holds its present position, the watchdog is disarmed and,
        when ``end`` (default: the options') says so, torque is released. Safe from any thread
        (it waits for a running tick), in every phase, and idempotent. Returns the error that
        kept a servo from confirming (the stream counts as stopped all the same), else ``None``."""
        streamer = self._streamer
        if streamer is None:
            return None
        try:
            streamer.stop(self.options.end if end is None else end)
        except BusError as exc:
            return exc
        finally:
            with self._lock:
                self._soft = None
        return None

    def close(self) -> BusError | None:
        """:meth:`stop`, then close the port when the follower owns the link."""
        try:
            return self.stop()
        finally:
            if self.owns_link:
                self.link.close()

    def __enter__(self) -> LiveFollower:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class LiveFollowerFactory(Protocol):
    """Opens the arm on ``port`` (connect check done) and returns a follower owning the link;
    :func:`open_live_follower` with the command line's settings bound. Raises
    :class:`~robopose.errors.ServoMismatch` or :class:`~robopose.errors.BusError` (a
    :class:`~robopose.errors.PortLost` when the port went away)."""

    def __call__(self, arm: Arm, port: str, *, latency_ms: float | None = None,
                 options: FollowOptions | None = None) -> LiveFollower: ...


def open_live_follower(arm: Arm, port: str, *, latency_ms: float | None = None,
                       options: FollowOptions | None = None, clock: Clock | None = None,
                       retries: int = 2) -> LiveFollower:
    """Open ``arm``'s bus on ``port`` (at the arm's baud rate and protocol; ``latency_ms`` [ms]
    sizes the reply timeout, ``None``: the adapter's), check every servo, and return a follower
    that owns the link (:meth:`LiveFollower.close` closes the port). Nothing moves. A connect
    check that failed because the port went away raises that :class:`~robopose.errors.PortLost`;
    the port is closed again on any failure."""
    bus = DynamixelBus(port, arm.bus.baudrate, arm.bus.protocol, retries=retries,
                       latency_timer_ms=latency_ms)
    link = ArmLink(arm, bus)
    try:
        link.connect()
    except ServoMismatch as exc:
        link.close()
        if bus.lost is not None:
            raise bus.lost from exc
        raise
    except BaseException:
        link.close()
        raise
    return LiveFollower(link, options, clock, owns_link=True)
