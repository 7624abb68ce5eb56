"""Streaming set points to an arm, one tick at a time, with every safety check on the way.

A :class:`Streamer` is the session object both ``robopose play`` and the editor's live mode use:
:meth:`Streamer.start` writes the caps into the servos' profile registers, enables torque
without moving (Goal := Present, then Torque Enable) and, once every servo answered, arms the
Bus Watchdog of all of them in one Sync Write, read back. Each :meth:`Streamer.command` refuses
a target that is not finite, clamps it to the limits and to the cap over the time that really
passed, checks the ticks once more, sends one Sync Write of Goal Position and reads Present
Position back in one (Fast) Sync Read; :meth:`Streamer.stop` holds the arm where it is and may
release torque. A servo that stays silent past the budget, raises its Alert bit, stops
following its goals, moves faster than its cap or whose watchdog tripped stops the whole arm in
that same tick and raises an error that names it (the reading back and its checks are
:class:`~robopose.drivers.stream_readback.ReadBack`'s). After a pause the stream leads in again
from the measured position. The streamer talks to the :class:`ArmLink` only, never to its bus.

A stop is sticky: once :meth:`Streamer.request_stop` or :meth:`Streamer.stop` was called,
:meth:`Streamer.start` raises :class:`~robopose.errors.StopRequested` (nothing moves) until the
caller re-arms the streamer with :meth:`Streamer.rearm`, so a stop pressed before a loop got
going is never undone by that loop's start.
"""

from __future__ import annotations

import itertools
import math
import threading

import numpy as np

from robopose.drivers.collision_guard import CollisionGuard, CollisionStop
from robopose.drivers.link import ArmLink
from robopose.drivers.motion_watch import MotionWatch
from robopose.drivers.pacing import Clock, MonotonicClock
from robopose.drivers.safety import CommandLimiter, check_wire, step_bound_ticks
from robopose.drivers.servo_caps import ServoCaps, apply_servo_caps, restore_servo_caps
from robopose.drivers.stream_readback import ReadBack
from robopose.drivers.stream_reads import disarm_watchdog, fast_read_works, rearm_watchdog
from robopose.drivers.stream_types import EndAction, StreamOptions, StreamReport, StreamState
from robopose.errors import BusError, StopRequested, UnsafeCommand
from robopose.model import Pose

__all__ = ["EndAction", "StreamOptions", "StreamReport", "StreamState", "Streamer"]


class Streamer:
    """A streaming session on a connected :class:`ArmLink` (see the module docstring)."""

    def __init__(self, link: ArmLink, options: StreamOptions | None = None,
                 clock: Clock | None = None) -> None:
        if not link.connected:
            raise BusError("connect the arm link before streaming")
        self.link = link
        self.options = options or StreamOptions()
        self.clock = clock or MonotonicClock()
        self.state = StreamState.IDLE
        self.limiter = CommandLimiter([s.joint for s in link.servos], link.lower(), link.upper(),
                                      link.velocity_caps())
        self.readings = ReadBack(link, self.options, self._emergency_hold)
        self._lock = threading.RLock()
        self._request_ids = itertools.count(1)
        self._stop_requests = 0  # how many stops were requested since construction or rearm()
        n = len(link.servos)
        self._goal = np.zeros(n)
        self._previous_goal = np.zeros(n)
        self._goal_ticks = np.zeros(n, dtype=np.int64)
        self._ticks = 0
        self._retry_base = 0
        self._base: Pose = link.arm.tree.zero_pose()
        self._indices = link.indices
        self._names = tuple(s.joint for s in link.servos)
        self._last_tick = 0.0
        self._last_command = 0.0
        self._next_watchdog_check = math.inf
        self._rearms = 0
        self._lead_ins = 0
        watchdog = self.options.watchdog_s
        # A pause this long may have let the servos' watchdog stop them (they then ignore goals).
        self._watchdog_margin = 0.8 * watchdog if watchdog > 0 else math.inf
        self._caps = ServoCaps()
        self.guard: CollisionGuard | None = (
            CollisionGuard(link.arm, self.options.collision_margin)
            if self.options.avoid_collisions and link.arm.collision is not None else None)

    # ------------------------------------------------------------------ session
    def start(self, base: Pose | None = None) -> Pose:
        """Enable torque without moving and arm the watchdog; returns the measured pose
        (just the measured pose when already streaming).

        ``base`` supplies the joints without a servo (default: the zero pose). Raises
        :class:`StopRequested`, without touching the bus, once a stop was requested and the
        streamer was not re-armed since (see :meth:`rearm`)."""
        with self._lock:
            if self.stop_requested:
                raise StopRequested(f"a stop was requested (the stream is {self.state.value}); "
                                    "rearm() the streamer to start it again")
            if self.state is StreamState.STREAMING:
                return self.measured()
            if base is not None:
                self._base = base
            link, options = self.link, self.options
            self._retry_base = link.retry_count
            watchdog = options.watchdog_s > 0
            if watchdog:
                # A tripped watchdog leaves Goal Position read-only and only clears through 0;
                # cleared for all at once, before the goals of torque on are written.
                link.arm_watchdog_all(0)
            if options.servo_caps and not self._caps.written:
                self._caps = apply_servo_caps(link, options.rate_hz, options.servo_acceleration)
            try:
                goal = link.torque_on()
                self.readings.fast = options.fast_read and fast_read_works(link)
                # Armed only once every servo answered, all in one Sync Write, read back: armed
                # one by one, retries on later servos let the first ones trip meanwhile.
                self.readings.fresh()
                if watchdog:
                    link.arm_watchdog_all(options.watchdog_s)
            except BaseException:
                self.state = StreamState.FAULTED
                self._disarm_watchdog()
                raise
            self._set_goal(goal.copy(), link.to_ticks(goal))
            self.readings.begin_watch(self._caps)
            now = self.clock.now()
            self._last_tick = self._last_command = now  # the watchdog counts from here
            self._next_watchdog_check = now + options.watchdog_check_s if (
                watchdog and options.watchdog_check_s > 0) else math.inf
            self.state = StreamState.STREAMING
            return self.measured()

    @property
    def period(self) -> float:
        return 1.0 / self.options.rate_hz

    @property
    def watch(self) -> MotionWatch | None:
        """The motion watch in force (``None`` without ``check_motion`` or before a start)."""
        return self.readings.watch

    @property
    def stop_requested(self) -> bool:
        """Whether a stop was requested (:meth:`request_stop` or :meth:`stop`) and not re-armed."""
        return self._stop_requests > 0

    @property
    def stop_requests(self) -> int:
        """How many stops were requested since construction or :meth:`rearm`; a loop that began
        stopping compares it with the count it acted on to see a second request."""
        return self._stop_requests

    def request_stop(self) -> None:
        """Ask the loop driving this streamer to stop softly (safe from any thread, no lock:
        it never waits for a running tick). Sticky until :meth:`rearm`."""
        self._stop_requests = next(self._request_ids)

    def rearm(self) -> None:
        """Deliberately forget every earlier stop request, so :meth:`start` may run again; a
        stopped or faulted stream becomes idle (its counters keep running)."""
        with self._lock:
            self._request_ids = itertools.count(1)
            self._stop_requests = 0
            if self.state in (StreamState.STOPPED, StreamState.FAULTED):
                self.state = StreamState.IDLE

    def measured(self) -> Pose:
        """The last measured pose (Present Position; joints without a servo from the base)."""
        return self.link.pose_from(self.readings.present, self._base)

    def commanded(self) -> Pose:
        """The last goal pose sent."""
        return self.link.pose_from(self._goal, self._base)

    def commanded_velocity(self) -> np.ndarray:
        """The velocity of the last command [rad/s or m/s] in link order: its step from the goal
        before it over one nominal tick. Zero after a start or a hold."""
        return (self._goal - self._previous_goal) * self.options.rate_hz

    # ------------------------------------------------------------------ one tick
    def command(self, target: Pose | np.ndarray) -> None:
        """One tick: clamp ``target`` (a full pose, or values in link order [rad or m]), send it
        and read the arm back (see :meth:`measured`). Raises :class:`ServoSilent` or
        :class:`HardwareFault` after stopping the arm."""
        with self._lock:
            if self.state is not StreamState.STREAMING:
                hint = "rearm() and start() it again" if self.stop_requested else "start() it first"
                raise BusError(f"the stream is {self.state.value}; {hint}")
            if isinstance(target, Pose):
                wanted = target.q[self._indices]
                self._base = target
            else:
                wanted = np.asarray(target, float)
            now = self.clock.now()
            if now - self._last_tick > min(self._watchdog_margin, self.options.resume_after_s):
                self._resume(now)
                now = self.clock.now()  # the re-arm and the reading took time on the wire
            self._last_tick = now
            # The step is bounded by the time that really passed, and never by more than a
            # nominal tick: a late tick licenses no bigger step, and the ticks bunched up after
            # it cannot catch up, so over any window the motion stays within the cap.
            dt = min(self.period, max(0.0, now - self._last_command))
            link = self.link
            try:
                goal = self.limiter.limit(wanted, self._goal, dt)
                ticks = link.to_ticks(goal)
                if self.guard is not None and not self._guard_admits(self.guard, ticks, wanted):
                    goal, ticks = self._goal, self._goal_ticks  # hold the last free pose
                check_wire(self._names, ticks, self._goal_ticks, link.tick_low, link.tick_high,
                           step_bound_ticks(self.limiter.velocity_cap, dt, link.joint_per_tick))
            except UnsafeCommand:
                self._emergency_hold()
                raise
            previous = self._goal
            link.send_ticks(ticks)
            self._goal, self._previous_goal, self._goal_ticks = goal, previous, ticks
            self._last_command = now
            self._ticks += 1
            self.readings.after_goal(previous, goal, self.clock.now(), self.clock.now)
            if now >= self._next_watchdog_check:
                self._next_watchdog_check = now + self.options.watchdog_check_s
                self.readings.check_watchdog()

    def _resume(self, now: float) -> None:
        """After a pause: re-arm a watchdog that may have tripped, and lead in from the
        measured position (the servos may have stopped anywhere on the way to the last goal)."""
        if now - self._last_tick > self._watchdog_margin and \
                rearm_watchdog(self.link, self.options.watchdog_s):
            self._rearms += 1
        try:
            present = self.readings.fresh()
        except BusError:
            self._emergency_hold()
            raise
        self._set_goal(present.copy(), self.link.holding_ticks(self.readings.present_ticks))
        self._last_command = self.clock.now() - self.period  # a step from the measured position
        self._lead_ins += 1
        self.readings.reset_watch()

    def try_command(self, target: Pose | np.ndarray) -> bool:
        """:meth:`command`; ``False`` (nothing sent) when the stream was stopped meanwhile —
        another thread called :meth:`stop` — so the loop driving the stream ends there."""
        with self._lock:
            if self.state is StreamState.STOPPED:
                return False
            self.command(target)
            return True

    def _set_goal(self, goal: np.ndarray, ticks: np.ndarray) -> None:
        """The goal now in force [rad or m; ticks] was not the caller's (torque on, a hold, a
        lead-in): no velocity, and the collision guard starts from it."""
        self._goal = goal
        self._previous_goal = goal
        self._goal_ticks = ticks
        if self.guard is not None:
            self.guard.reset(self.link.pose_from(self.link.to_joint(ticks), self._base).q)

    def _hold_at_present(self) -> None:
        """Every servo holds where it is now (see :meth:`ArmLink.hold_at_present`)."""
        present, ticks = self.link.hold_at_present(self.readings.present_ticks)
        self.readings.held(present)
        self._set_goal(self.link.to_joint(ticks), ticks)

    def _emergency_hold(self) -> None:
        """Stop every servo where it is now (Goal := last Present), then mark the stream faulted."""
        self.state = StreamState.FAULTED
        try:
            self._hold_at_present()
        finally:
            self._disarm_watchdog()

    # ------------------------------------------------------------------ collisions
    @property
    def collision_stop(self) -> CollisionStop | None:
        """Why the stream holds instead of following (``None``: it follows, or no guard)."""
        return self.guard.stop if self.guard is not None else None

    def _guard_admits(self, guard: CollisionGuard, ticks: np.ndarray, wanted: np.ndarray) -> bool:
        """The goal as the servos will get it (rounded to ticks) checked against the last."""
        inside = np.minimum(np.maximum(wanted, self.limiter.lower), self.limiter.upper)
        return guard.admit_servo_goal(self._base.q, self._indices, self.link.to_joint(ticks),
                                      inside)

    def _disarm_watchdog(self) -> None:
        if self.options.watchdog_s > 0:
            disarm_watchdog(self.link)

    # ------------------------------------------------------------------ stopping
    def hold(self) -> None:
        """Emergency stop: every servo holds its present position from this tick on."""
        with self._lock:
            if self.state is StreamState.STREAMING:
                self._hold_at_present()

    def stop(self, end: EndAction = EndAction.HOLD) -> None:
        """End the session (safe from any thread; waits for a running tick): hold the present
        pose, disarm the watchdog, and release torque when ``end`` says so. Idempotent; counts
        as a stop request, so a later :meth:`start` refuses until :meth:`rearm`."""
        self.request_stop()
        with self._lock:
            was = self.state
            if was not in (StreamState.STREAMING, StreamState.FAULTED):
                return
            # Stopped even if a servo stays silent below: no later command may go out.
            if was is StreamState.STREAMING:
                self.state = StreamState.STOPPED
            steps = [self._hold_at_present] if was is StreamState.STREAMING else []
            steps.append(self._disarm_watchdog)
            if end is EndAction.RELEASE:
                steps.append(self.link.torque_off)
            steps.append(self._restore_caps)
            _run_all(steps)

    def _restore_caps(self) -> None:
        if self.options.restore_profile and self._caps.previous:
            caps, self._caps = self._caps, ServoCaps()
            restore_servo_caps(self.link, caps)

    def __enter__(self) -> Streamer:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def report(self) -> StreamReport:
        link, readings = self.link, self.readings
        return StreamReport(
            ticks=self._ticks, clamps=self.limiter.counts(),
            retries=link.retry_count - self._retry_base, missed_replies=readings.missed,
            tracking_joints=tuple(s.joint for s in link.servos),
            worst_tracking=tuple(float(v) for v in readings.worst), fast_read=readings.fast,
            tracking_units=tuple(link.arm.tree.joint(s.joint).kind.unit for s in link.servos),
            watchdog_rearms=self._rearms, servo_caps=bool(self._caps.written),
            lead_ins=self._lead_ins,
            collision_stops=self.guard.stops if self.guard is not None else 0,
        )


def _run_all(steps: list) -> None:
    """Run every step even when one raises; the first error is raised once all ran (a stop
    must reach its last step: the release, the restored caps)."""
    first: BaseException | None = None
    for step in steps:
        try:
            step()
        except BaseException as exc:  # re-raised below, after the others ran
            if first is None:
                first = exc
    if first is not None:
        raise first
