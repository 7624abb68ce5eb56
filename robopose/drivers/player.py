"""Playing motions on a :class:`~robopose.drivers.streamer.Streamer`: soft start, the animation
at a paced rate, soft stop — and the statistics of the run.

The soft start and stop are planned by :func:`robopose.motion.plan_transition` within the
servo caps (scaled by ``transition_speed``); the animation is sampled on the tick grid.
A stop request (another thread, or Ctrl-C) ends the animation at the current tick, brakes from
the commanded velocity within the acceleration caps (:mod:`robopose.drivers.braking`) and blends
to the exit pose; a second request (or Ctrl-C) while braking or blending holds the arm where it
is. A stop requested before the run began refuses it: nothing moves. So does a run any part of
which collides, when the streamer guards against collisions (:mod:`robopose.drivers.
collision_plan`): the report names the part, the time, the pair and the depth. A fault ends the
run at once, the arm held by the streamer; it is returned in the report.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from robopose.drivers.braking import acceleration_caps, brake_path
from robopose.drivers.collision_plan import check_move, check_play, full_caps, measured_before_start
from robopose.drivers.live_follower import LiveFollower
from robopose.drivers.pacing import Pacer
from robopose.drivers.play_types import Phase, PlaybackReport, PlayOptions, Progress
from robopose.drivers.streamer import Streamer, StreamState
from robopose.errors import BusError, StopRequested
from robopose.model import Pose
from robopose.motion import Animation, Transition, plan_transition

__all__ = ["Phase", "PlayOptions", "PlaybackReport", "Progress", "move_to", "play"]

CHUNK_TICKS = 256  # animation samples computed at once


class _Run:
    """One run's state: pacing, phase bookkeeping and stop handling. Every tick goes through
    the run's :class:`~robopose.drivers.live_follower.LiveFollower` (the soft start included)."""

    def __init__(self, follower: LiveFollower, clock_rate: float,
                 on_progress: Callable[[Progress], None] | None) -> None:
        self.follower = follower
        streamer = follower.streamer
        assert streamer is not None, "a run's follower drives the run's streamer"
        self.streamer: Streamer = streamer
        self.pacer = Pacer(self.streamer.clock, clock_rate)
        self.on_progress = on_progress
        self.phases: list[tuple[Phase, float]] = []
        self.interrupted = False
        self.halted = False
        self.refused = False
        self.held = False
        self._acted_on = 0  # stop requests this run already answered (by starting a soft stop)

    def stopping(self) -> bool:
        """Whether a stop request came that this run has not acted on yet."""
        return self.streamer.stop_requests > self._acted_on

    def act_on_stop_requests(self) -> None:
        """The run is stopping softly now: only a further request counts from here on."""
        self._acted_on = self.streamer.stop_requests

    def stream(self, phase: Phase, duration: float, target_at: Callable[[int], np.ndarray] | None,
               ticks: int | None) -> None:
        """Stream ``target_at(k)`` for tick ``k`` of this phase until ``ticks`` ticks ran
        (``None``: forever) or a stop is requested (Ctrl-C counts as one). Without
        ``target_at``, the follower's soft start runs until it settled (its time, not the
        tick count, ends it)."""
        first: float | None = None
        k = 0
        follower = self.follower
        try:
            while ticks is None or k < ticks:
                if self.streamer.state is StreamState.STOPPED:
                    self.halted = True  # stopped from another thread: the arm already holds
                    break
                if self.stopping() or (target_at is None and not follower.settling):
                    break
                deadline = self.pacer.wait()
                if first is None:
                    first = deadline
                k = round((deadline - first) * self.pacer.rate_hz)
                if ticks is not None and k >= ticks:
                    k = ticks - 1
                if target_at is not None:
                    follower.target(target_at(k))
                if not follower.tick(deadline):
                    self.halted = True  # stopped from another thread: the arm already holds
                    break
                if self.on_progress is not None:
                    self.on_progress(Progress(phase, k / self.pacer.rate_hz, duration,
                                              self.streamer.measured()))
                k += 1
        except KeyboardInterrupt:
            self.interrupted = True
            self.streamer.request_stop()
        finally:
            self.phases.append((phase, k / self.pacer.rate_hz))

    def soft_start(self, phase: Phase) -> None:
        """The follower's soft start, tick by tick, as phase ``phase``."""
        plan = self.follower.soft_start
        self.stream(phase, plan.duration if plan is not None else 0.0, None, None)

    def transition(self, phase: Phase, plan: Transition) -> None:
        rate = self.pacer.rate_hz
        ticks = max(1, math.ceil(plan.duration * rate - 1e-9) + 1)
        targets = _transition_targets(plan, rate, ticks, self.streamer.link.indices)
        self.stream(phase, plan.duration, targets, ticks)


def _transition_targets(plan: Transition, rate: float, ticks: int,
                        indices: np.ndarray) -> Callable[[int], np.ndarray]:
    """``target(k)`` [link order: the servoed joints at tree ``indices``] for transition tick
    ``k`` of ``ticks``, computed in chunks (a long, slow move at a high rate must not be sampled
    whole up front); the last tick is the goal."""
    chunk = _Chunk()
    goal = plan.goal.q[indices]

    def target(k: int) -> np.ndarray:
        if k >= ticks - 1:
            return goal
        if not chunk.holds(k):
            ks = np.arange(k, min(k + CHUNK_TICKS, ticks))
            chunk.fill(k, plan.sample_many(ks / rate)[:, indices])
        return chunk.row(k)

    return target


def _animation_targets(animation: Animation, rate: float, speed: float,
                       indices: np.ndarray) -> Callable[[int], np.ndarray]:
    """``target(k)`` [link order] for animation tick ``k``, computed in chunks on the tick grid."""
    chunk = _Chunk()

    def target(k: int) -> np.ndarray:
        if not chunk.holds(k):
            times = [animation.playback_time(v * speed / rate) for v in range(k, k + CHUNK_TICKS)]
            chunk.fill(k, animation.sample_many(times)[:, indices])
        return chunk.row(k)

    return target


class _Chunk:
    """Targets of ticks ``start ..`` computed at once, shape (ticks, servos)."""

    def __init__(self) -> None:
        self.start = -1
        self.q: np.ndarray | None = None

    def holds(self, k: int) -> bool:
        return self.q is not None and 0 <= k - self.start < len(self.q)

    def fill(self, start: int, q: np.ndarray) -> None:
        self.start, self.q = start, q

    def row(self, k: int) -> np.ndarray:
        assert self.q is not None
        return self.q[k - self.start]


def _finish(run: _Run, streamer: Streamer, options: PlayOptions, fault: BusError | None) -> PlaybackReport:
    # The one stop path; e.g. a servo that went silent cannot confirm its release.
    fault = fault or run.follower.stop(options.end)
    return PlaybackReport(run.pacer.stats(), streamer.report(), tuple(run.phases), run.interrupted,
                          fault, run.halted or run.refused, run.refused, run.held)


def _start(run: _Run, goal: Pose) -> Pose | None:
    """Start the stream and plan the soft start to ``goal``; ``None`` (the run refused,
    nothing sent) when a stop was requested already — pressed before this run got going, it
    must hold rather than be undone."""
    try:
        return run.follower.start(goal)
    except StopRequested:
        run.refused = True
        return None


def _refused(run: _Run, streamer: Streamer, collision: str) -> PlaybackReport:
    """The report of a run refused before it began because part of it collides: the stream
    is left as it was (idle, or holding where it is), nothing was sent."""
    return PlaybackReport(run.pacer.stats(), streamer.report(), (), False, None, True, True,
                          False, collision)


def _brake(run: _Run, streamer: Streamer) -> None:
    """Slow from the commanded velocity to rest within the acceleration caps."""
    rate = run.pacer.rate_hz
    path = brake_path(streamer.commanded().q[streamer.link.indices], streamer.commanded_velocity(),
                      acceleration_caps(streamer.link), rate)
    if len(path):
        run.stream(Phase.BRAKE, len(path) / rate, lambda k: path[k], len(path))


def _soft_stop(run: _Run, streamer: Streamer, options: PlayOptions, rest: Pose | None) -> None:
    if not options.soft_stop or rest is None or run.halted:
        return
    run.act_on_stop_requests()  # the first request ended the animation; a second holds
    _brake(run, streamer)
    if not run.stopping() and not run.halted:
        plan = plan_transition(streamer.link.arm, streamer.commanded(), rest,
                               speed_fraction=options.transition_speed)
        run.transition(Phase.SOFT_STOP, plan)
    if run.stopping() and not run.halted:
        streamer.hold()
        run.held = True


def play(streamer: Streamer, animation: Animation, options: PlayOptions | None = None,
         on_progress: Callable[[Progress], None] | None = None) -> PlaybackReport:
    """Play ``animation`` on the arm behind ``streamer``: start without moving, soft start to
    the first frame, the animation, braking and soft stop to the exit pose, then hold or
    release. A stop requested before the run refuses it (``PlaybackReport.refused``), and so
    does a collision anywhere in the run (``PlaybackReport.collision`` says where)."""
    options = options or PlayOptions()
    arm = streamer.link.arm
    if options.loop is not None:
        animation = animation.with_loop(options.loop)
    rest = options.exit_pose if options.exit_pose is not None else arm.named_pose("rest")
    rest = rest.clip(arm.tree)
    # Soft start into the limits: a first frame outside them is clamped on the way anyway.
    first = animation.first_pose.clip(arm.tree)
    run = _Run(LiveFollower.around(streamer, options.transition_speed, options.end),
               streamer.options.rate_hz, on_progress)
    fault: BusError | None = None
    try:
        if streamer.guard is not None and not streamer.stop_requested:
            here = measured_before_start(streamer, first)
            plan = plan_transition(arm, here, first, speed_fraction=options.transition_speed)
            end = (plan_transition(arm, animation.last_pose.clip(arm.tree), rest,
                                   speed_fraction=options.transition_speed)
                   if options.soft_stop else None)
            found = check_play(arm, streamer.guard, animation, plan, end, streamer.options.rate_hz,
                               full_caps(streamer))
            if found is not None:
                return _refused(run, streamer, found)
        if _start(run, first) is None:
            return _finish(run, streamer, options, None)
        run.soft_start(Phase.SOFT_START)
        if not run.stopping() and not run.halted:
            duration = animation.playback_duration / options.speed
            ticks = None if math.isinf(duration) else max(1, math.ceil(duration * run.pacer.rate_hz) + 1)
            targets = _animation_targets(animation, run.pacer.rate_hz, options.speed,
                                         streamer.link.indices)
            run.stream(Phase.ANIMATION, duration, targets, ticks)
        _soft_stop(run, streamer, options, rest)
    except BusError as exc:
        fault = exc
    except BaseException:
        run.follower.stop(options.end)
        raise
    return _finish(run, streamer, options, fault)


def move_to(streamer: Streamer, goal: Pose, options: PlayOptions | None = None,
            on_progress: Callable[[Progress], None] | None = None) -> PlaybackReport:
    """Go to ``goal`` safely: start without moving, one planned transition within the caps,
    then hold or release. A stop request brakes to rest within the acceleration caps where
    the arm is; a second one holds it at once. A stop requested before the move refuses it, and
    so does a planned path that collides."""
    options = options or PlayOptions()
    arm = streamer.link.arm
    run = _Run(LiveFollower.around(streamer, options.transition_speed, options.end),
               streamer.options.rate_hz, on_progress)
    fault: BusError | None = None
    try:
        goal = goal.clip(arm.tree)
        if streamer.guard is not None and not streamer.stop_requested:
            here = measured_before_start(streamer, goal)
            found = check_move(arm, streamer.guard, plan_transition(
                arm, here, goal, speed_fraction=options.transition_speed), streamer.options.rate_hz)
            if found is not None:
                return _refused(run, streamer, found)
        if _start(run, goal) is None:
            return _finish(run, streamer, options, None)
        run.soft_start(Phase.MOVE)
        if run.stopping() and not run.halted:
            run.act_on_stop_requests()
            _brake(run, streamer)
            if run.stopping() and not run.halted:
                streamer.hold()
                run.held = True
    except BusError as exc:
        fault = exc
    except BaseException:
        run.follower.stop(options.end)
        raise
    return _finish(run, streamer, options, fault)
