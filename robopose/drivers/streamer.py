"""Streaming set points to an arm, one tick at a time, with every safety check on the way.

A :class:`Streamer` is the session object both ``robopose play`` and the editor's live mode use:
:meth:`Streamer.start` enables torque without moving (Goal := Present, then Torque Enable) and
arms the Bus Watchdog; each :meth:`Streamer.command` clamps the wanted pose, sends one Sync Write
of Goal Position and reads Present Position back in one (Fast) Sync Read; :meth:`Streamer.stop`
holds the arm where it is and may release torque. A servo that stays silent past the budget or
raises its Alert bit stops the whole arm in that same tick and raises an error that names it.

A stop is sticky: once :meth:`Streamer.request_stop` or :meth:`Streamer.stop` was called,
:meth:`Streamer.start` raises :class:`~robopose.errors.StopRequested` (nothing moves) until the
caller re-arms the streamer with :meth:`Streamer.rearm`, so a stop pressed before a loop got
going is never undone by that loop's start.
"""

from __future__ import annotations

import contextlib
import itertools
import math
import threading

import numpy as np

from robopose.drivers.link import ArmLink
from robopose.drivers.pacing import Clock, MonotonicClock
from robopose.drivers.registers import hardware_error_names, interpret_status
from robopose.drivers.safety import CommandLimiter
from robopose.drivers.stream_types import EndAction, StreamOptions, StreamReport, StreamState
from robopose.errors import BusError, HardwareFault, ServoSilent, StopRequested
from robopose.model import Pose

__all__ = ["EndAction", "StreamOptions", "StreamReport", "StreamState", "Streamer"]


class Streamer:
    """A streaming session on a connected :class:`ArmLink` (see the module docstring)."""

    def __init__(self, link: ArmLink, options: StreamOptions | None = None,
                 clock: Clock | None = None) -> None:
        if link.ticks is None:
            raise BusError("connect the arm link before streaming")
        self.link = link
        self.options = options or StreamOptions()
        self.clock = clock or MonotonicClock()
        self.state = StreamState.IDLE
        self.limiter = CommandLimiter([s.joint for s in link.servos], link.lower(), link.upper(),
                                      link.velocity_caps())
        self._lock = threading.RLock()
        self._request_ids = itertools.count(1)
        self._stop_requests = 0  # how many stops were requested since construction or rearm()
        n = len(link.servos)
        self._goal = np.zeros(n)
        self._previous_goal = np.zeros(n)
        self._present = np.zeros(n)
        self._silent = np.zeros(n, dtype=np.int64)
        self._worst = np.zeros(n)
        self._ticks = 0
        self._missed = 0
        self._retry_base = 0
        self._fast = False
        self._base: Pose = link.arm.tree.zero_pose()
        self._indices = link.indices
        self._last_tick = 0.0
        self._rearms = 0
        watchdog = self.options.watchdog_s
        # A pause this long may have let the servos' watchdog stop them (they then ignore goals).
        self._watchdog_margin = 0.8 * watchdog if watchdog > 0 else math.inf
        self._ids = list(link.ids)
        self._present_reg = link.table.present_position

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
            self._retry_base = self.link.bus.retry_count
            present = self.link.torque_on()
            self._present = present.copy()
            self._goal = present.copy()
            self._previous_goal = self._goal
            self._fast = self.options.fast_read and self._probe_fast_read()
            if self.options.watchdog_s > 0:
                self.link.set_watchdog(0)  # a tripped watchdog only clears through 0
                self.link.set_watchdog(self.options.watchdog_s)
            self._last_tick = self.clock.now()  # the watchdog counts from here
            self.state = StreamState.STREAMING
            return self.measured()

    def _probe_fast_read(self) -> bool:
        if self.link.protocol != 2:
            return False
        reg = self.link.table.present_position
        for _ in range(2):
            result = self.link.bus.sync_read(reg, self.link.ids, fast=True)
            if not result.missing:
                return True
        return False

    @property
    def period(self) -> float:
        return 1.0 / self.options.rate_hz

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
        return self.link.pose_from(self._present, self._base)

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
            if now - self._last_tick > self._watchdog_margin:
                self._rearm_watchdog()
            self._last_tick = now
            # The step cap is per nominal tick: a late tick never licenses a bigger step, so the
            # arm lags behind a stalled loop rather than catching up fast.
            goal = self.limiter.limit(wanted, self._goal, self.period)
            previous = self._goal
            self.link.send_goals(goal)
            self._goal, self._previous_goal = goal, previous
            self._ticks += 1
            self._read_back(previous)

    def try_command(self, target: Pose | np.ndarray) -> bool:
        """:meth:`command`; ``False`` (nothing sent) when the stream was stopped meanwhile —
        another thread called :meth:`stop` — so the loop driving the stream ends there."""
        with self._lock:
            if self.state is StreamState.STOPPED:
                return False
            self.command(target)
            return True

    def _read_back(self, previous_goal: np.ndarray) -> None:
        link = self.link
        result = link.bus.read_group(self._present_reg, self._ids, fast=self._fast,
                                     retries=self.options.retries)
        values, errors = result.values, result.errors
        ticks = np.fromiter((values.get(i, 0) for i in self._ids), float, len(self._ids))
        if not result.missing:  # the common case, kept cheap
            self._present = link.ticks.to_joint(ticks)
            self._silent[:] = 0
        else:
            answered = np.array([i in values for i in self._ids])
            if answered.any():
                self._present = np.where(answered, link.ticks.to_joint(ticks), self._present)
            self._missed += int(np.count_nonzero(~answered))
            self._silent = np.where(answered, 0, self._silent + 1)
        np.maximum(self._worst, np.abs(self._present - previous_goal), out=self._worst)
        if any(errors.values()):
            for k, servo_id in enumerate(self._ids):
                error = errors.get(servo_id, 0)
                if error and interpret_status(link.protocol, error).alert:
                    self._fault_hardware(k, error)
        if result.missing:
            over = np.flatnonzero(self._silent >= self.options.silence_ticks)
            if over.size:
                k = int(over[0])
                servo = link.servos[k]
                self._emergency_hold()
                raise ServoSilent(servo.id, servo.joint, "Present Position",
                                  int(self._silent[k]) * (1 + self.options.retries))

    def _fault_hardware(self, k: int, status_error: int) -> None:
        link = self.link
        servo = link.servos[k]
        self._emergency_hold()
        bits = status_error
        reg = servo.table.hardware_error
        if reg is not None:
            try:
                bits = link.bus.read(servo.id, reg)
            except BusError:
                bits = 0
        raise HardwareFault(servo.id, servo.joint, bits, hardware_error_names(link.protocol, bits)
                            or ("unreported",))

    def _emergency_hold(self) -> None:
        """Stop every servo where it is now (Goal := last Present), then mark the stream faulted."""
        self.state = StreamState.FAULTED
        try:
            self.link.send_goals(self._present)
            self._goal = self._present.copy()
            self._previous_goal = self._goal
        finally:
            self._disarm_watchdog()

    def _rearm_watchdog(self) -> None:
        if self.link.set_watchdog(0):
            self.link.set_watchdog(self.options.watchdog_s)
            self._rearms += 1

    def _disarm_watchdog(self) -> None:
        if self.options.watchdog_s > 0:
            # A silent servo cannot be disarmed; its own watchdog stops it.
            with contextlib.suppress(BusError):
                self.link.set_watchdog(0)

    # ------------------------------------------------------------------ stopping
    def hold(self) -> None:
        """Emergency stop: every servo holds its present position from this tick on."""
        with self._lock:
            if self.state is StreamState.STREAMING:
                self.link.send_goals(self._present)
                self._goal = self._present.copy()
                self._previous_goal = self._goal

    def stop(self, end: EndAction = EndAction.HOLD) -> None:
        """End the session (safe from any thread; waits for a running tick): hold the present
        pose, disarm the watchdog, and release torque when ``end`` says so. Idempotent; counts
        as a stop request, so a later :meth:`start` refuses until :meth:`rearm`."""
        self.request_stop()
        with self._lock:
            was = self.state
            if was in (StreamState.STREAMING, StreamState.FAULTED):
                # Stopped even if a servo stays silent below: no later command may go out.
                if was is StreamState.STREAMING:
                    self.state = StreamState.STOPPED
                try:
                    if was is StreamState.STREAMING:
                        self.link.send_goals(self._present)
                        self._goal = self._present.copy()
                        self._previous_goal = self._goal
                finally:
                    try:
                        self._disarm_watchdog()
                    finally:
                        if end is EndAction.RELEASE:
                            self.link.torque_off()

    def __enter__(self) -> Streamer:
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def report(self) -> StreamReport:
        return StreamReport(
            ticks=self._ticks, clamps=self.limiter.counts(),
            retries=self.link.bus.retry_count - self._retry_base, missed_replies=self._missed,
            tracking_joints=tuple(s.joint for s in self.link.servos),
            worst_tracking=tuple(float(v) for v in self._worst), fast_read=self._fast,
            tracking_units=tuple(self.link.arm.tree.joint(s.joint).kind.unit for s in self.link.servos),
            watchdog_rearms=self._rearms,
        )
