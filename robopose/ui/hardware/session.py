"""The hardware panel's connection to the bus: the one place in the editor that does bus I/O.

:class:`HardwareSession` carries out a :class:`~robopose.ui.hardware.state.HardwareState`'s
requests through :mod:`robopose.drivers` and returns the next state, once per frame:

- live mode streams the on-screen pose through a :class:`~robopose.drivers.Streamer` (torque on
  without a jump, a planned soft start, the clamps and caps of its limiter, fault stops), one
  tick per frame, and shows the measured pose it reads back; :meth:`HardwareSession.playback_step`
  paces the on-screen playback to those ticks, so a motion within the caps is never clamped;
- the animation plays on the bus through :func:`robopose.drivers.play` on a thread, with its
  statistics at the end; a stop halts it through the streamer, which is safe from any thread;
- any :class:`~robopose.errors.BusError` the driver raises stops streaming and is shown by name.

Port names come in as strings; ``sim://`` (the simulated bus) is turned into a real URL by the
``resolve_port`` callback the caller supplies, so this module never imports the simulator.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from robopose.drivers import (
    ArmLink,
    Clock,
    DynamixelBus,
    EndAction,
    Streamer,
    StreamOptions,
    capture_pose,
)
from robopose.drivers import release as release_joints
from robopose.errors import BusError, ServoMismatch
from robopose.model import Arm, Pose
from robopose.motion import Animation, Transition, check, plan_transition
from robopose.ui import effects as fx
from robopose.ui.hardware.playback import BusRun
from robopose.ui.hardware.ports import (
    PortLease,
    PortResolver,
    describe_check,
    describe_mismatch,
    system_ports,
)
from robopose.ui.hardware.state import (
    SIM_PORT,
    Captured,
    HardwareOptions,
    HardwareState,
    LinkStatus,
)
from robopose.ui.hardware.status import initial_rows, read_health


def _spawn_thread(work: Callable[[], None]) -> None:
    threading.Thread(target=work, name="robopose-bus-play", daemon=True).start()


class HardwareSession:
    """Bus I/O for the editor. ``driver_clock`` paces playback on the bus (the wall clock
    unless a test runs the simulated bus in virtual time); ``spawn`` starts that playback
    (a thread by default); ``list_ports`` lists the machine's serial ports."""

    def __init__(self, arm: Arm, resolve_port: PortResolver | None = None,
                 options: HardwareOptions | None = None, driver_clock: Clock | None = None,
                 list_ports: Callable[[], list[str]] = system_ports,
                 spawn: Callable[[Callable[[], None]], None] = _spawn_thread) -> None:
        self.arm = arm
        self.resolve_port = resolve_port
        self.options = options or HardwareOptions()
        self.driver_clock = driver_clock
        self.list_ports = list_ports
        self.spawn = spawn
        self.link: ArmLink | None = None
        self.lease: PortLease | None = None
        self.streamer: Streamer | None = None
        self._collision_said = None  # the collision stop the message last told of
        self.soft_start: Transition | None = None
        self.soft_start_t = 0.0  # [s] into the soft start, counted in driver ticks
        self._last_stream = 0.0  # [s] app time of the last live tick
        self.bus_run: BusRun | None = None
        self._last_poll = -1e9
        self._poll_index = 0

    # -- the frame -------------------------------------------------------------------------

    @property
    def period(self) -> float:
        """[s] one live tick: the streamer's step cap is the velocity cap times this."""
        return 1.0 / self.options.rate_hz

    def playback_step(self, state: HardwareState, dt: float) -> float:
        """How far [s] the on-screen playback may advance in a frame ``dt`` [s] long.

        While live, the arm follows the screen one driver tick per frame, and the streamer
        caps each tick's step to one nominal period whatever the frame took. So the playhead
        advances at most one period per frame (a slow frame slows the playback on screen
        rather than clamping joints one by one, which would bend the motion's path), and not
        at all while the soft start brings the arm to the screen."""
        if not state.live:
            return dt
        if state.settling:
            return 0.0
        return min(dt, self.period)

    def run(self, state: HardwareState, pose: Pose, now: float,
            animation: Animation | None = None, arm: Arm | None = None) -> HardwareState:
        """Carry out ``state``'s requests, then one tick: stream ``pose`` in live mode, else
        poll the servos; ``now`` [s] is the app's clock, ``animation`` what PLAY plays, ``arm``
        the arm as edited now (taken up at the next connect, never under a connected link)."""
        if arm is not None and self.link is None:
            self.arm = arm
        effects, state = state.effects, replace(state, effects=())
        if any(isinstance(e, fx.Hold) for e in effects):
            state = self._stop(state)  # before anything else queued in the same frame
        for effect in effects:
            if not isinstance(effect, fx.Hold):
                state = self._guarded(state, lambda s, e=effect: self._do(s, e, pose, now,
                                                                           animation))
        if self.bus_run is not None:
            state, finished, fault = self.bus_run.poll(state)
            if finished:
                self.bus_run = None
                if fault is not None:
                    state = self._faulted(state, fault)
        if self.link is None:
            return state
        if pose.names != self.arm.tree.names:  # the structure was edited while connected
            if state.live:
                state = replace(self._end_live(state), message="live mode stopped: the joint "
                                "structure changed; disconnect and connect again (F10)")
            return state
        due = self.bus_run is None and now - self._last_poll >= self.options.poll_s
        if due:
            self._last_poll = now
        if state.live and self.streamer is not None:
            state = self._guarded(state, lambda s: self._stream(s, pose, now))
            state = self._health(state) if due and state.live else state
        elif due:
            state = self._poll(state, pose)
        # Polls take a silent servo in their stride; a lost port ends the connection.
        if self.link is not None and self.link.bus.lost is not None:
            state = self._faulted(state, self.link.bus.lost)
        return state

    def _guarded(self, state: HardwareState, work) -> HardwareState:
        try:
            return work(state)
        except BusError as exc:
            return self._faulted(state, exc)

    def _faulted(self, state: HardwareState, exc: BusError) -> HardwareState:
        """The driver stopped the arm (or could not talk to it): streaming ends, named. A lost
        port (whatever error a layer above the bus made of it) also ends the connection."""
        if self.streamer is not None:
            with contextlib.suppress(BusError):
                self.streamer.stop(EndAction.HOLD)
            self.streamer = None
        self.soft_start = None
        if self.link is not None and self.link.bus.lost is not None:
            exc = self.link.bus.lost
            self.close()
            return replace(state, live=False, settling=False, playing=False,
                           status=LinkStatus.DISCONNECTED, fault=str(exc),
                           message=f"stopped: {exc}; connect again once it is back")
        status = LinkStatus.FAULTED if self.link is not None else LinkStatus.DISCONNECTED
        return replace(state, live=False, settling=False, status=status, fault=str(exc),
                       message=f"stopped: {str(exc).splitlines()[0]}")

    # -- requests --------------------------------------------------------------------------

    def _do(self, state: HardwareState, effect: fx.BusEffect, pose: Pose, now: float,
            animation: Animation | None) -> HardwareState:
        match effect:
            case fx.ListPorts():
                ports = (SIM_PORT, *self.list_ports())
                return replace(state, ports=ports, message=f"{len(ports) - 1} serial port(s) found")
            case fx.Connect(port):
                return self._connect(state, port or state.port)
            case fx.Disconnect():
                self.close()
                return replace(state, status=LinkStatus.DISCONNECTED, live=False, settling=False,
                               servos=(), measured=None, commanded=None, taught=(),
                               playing=False, message="disconnected")
        link = self.link
        if link is None:
            return replace(state, message="not connected")
        if isinstance(effect, fx.Live):
            return self._start_live(state, pose, now) if effect.on else self._end_live(state)
        if self.bus_run is not None:
            return replace(state, message="the animation is playing on the bus; stop it first")
        match effect:
            case fx.Torque(on, joints):
                state = self._end_live(state)
                if on:
                    link.torque_on(joints)
                else:
                    link.torque_off(joints)
                return self._mark_torque(state, joints, on)
            case fx.ReleaseServos(joints):
                state = self._end_live(state)
                released = tuple(release_joints(link, joints))
                state = self._mark_torque(state, None, True)
                return replace(self._mark_torque(state, released, False), taught=released,
                               message="teach: move " + ", ".join(released) + " by hand")
            case fx.CaptureMeasured(target):
                measured = capture_pose(link, base=pose, joints=state.taught or None)
                return replace(state, captured=Captured(measured, target), measured=measured,
                               message="captured the measured pose")
            case fx.PlayOnServos():
                return self._play(state, link, animation)
        return state

    def _play(self, state: HardwareState, link: ArmLink,
              animation: Animation | None) -> HardwareState:
        if animation is None or animation.duration <= 0.0:
            return replace(state, message="nothing to play: add two key frames")
        if animation.tree.names != self.arm.tree.names:
            return replace(state, message="the animation is for another joint structure; "
                           "reconnect first")
        report = check(self.arm, animation)
        if not report.ok:  # as robopose play: a motion over the caps does not go out
            return replace(state, message=f"pre-flight: {len(report.excesses)} excess(es) "
                           "over the caps; Ctrl+R retimes them")
        self.bus_run = BusRun(link, animation, self.options, self.driver_clock, self.spawn)
        return replace(state, playing=True, live=False, stats=(), fault=None,
                       message="playing the animation on the bus")

    def _connect(self, state: HardwareState, port: str) -> HardwareState:
        self.close()
        if port == SIM_PORT and self.resolve_port is None:
            return replace(state, check=("The simulated bus is not available here.",),
                           message="no simulated bus")
        lease = self.resolve_port(port) if self.resolve_port is not None else PortLease(port)
        bus = DynamixelBus(lease.url, self.arm.bus.baudrate, self.arm.bus.protocol,
                           latency_timer_ms=lease.latency_ms)
        link = ArmLink(self.arm, bus)
        try:
            link.connect()
        except ServoMismatch as exc:
            link.close()
            self._let_go(lease)
            if bus.lost is not None:  # the check failed because the port went away
                return replace(state, check=(f"Lost {port}: {bus.lost}",), message="connect failed")
            return replace(state, check=describe_mismatch(exc), message="connect check failed")
        except (BusError, OSError) as exc:
            link.close()
            self._let_go(lease)
            return replace(state, check=(f"Could not open {port}: {exc}",),
                           message="connect failed")
        self.link, self.lease = link, lease
        self._last_poll = -1e9
        return replace(state, status=LinkStatus.CONNECTED, port=port, fault=None,
                       check=describe_check(port, link), servos=initial_rows(link), taught=(),
                       message=f"connected to {port}")

    def _start_live(self, state: HardwareState, pose: Pose, now: float) -> HardwareState:
        o = self.options
        self.streamer = Streamer(self.link, StreamOptions(rate_hz=o.rate_hz,
                                                          watchdog_s=o.watchdog_s),
                                 self.driver_clock)
        present = self.streamer.start(base=pose)
        self._plan_soft_start(present, pose)
        self._last_stream = now
        state = self._mark_torque(state, None, True)
        return replace(state, live=True, settling=True, taught=(), fault=None,
                       status=LinkStatus.CONNECTED, measured=present)

    def _plan_soft_start(self, start: Pose, pose: Pose) -> None:
        self.soft_start = plan_transition(self.arm, start, pose.clip(self.arm.tree),
                                          speed_fraction=self.options.transition_speed)
        self.soft_start_t = 0.0

    def _within_a_step(self, pose: Pose) -> bool:
        """Whether ``pose`` is at most one tick's capped step from the last goal sent."""
        indices = self.link.indices
        wanted = pose.clip(self.arm.tree).q[indices]
        sent = self.streamer.commanded().q[indices]
        step = self.streamer.limiter.velocity_cap * self.period
        return bool(np.all(np.abs(wanted - sent) <= step))

    def _end_live(self, state: HardwareState) -> HardwareState:
        if self.streamer is not None:
            self.streamer.stop(EndAction.HOLD)
            self.streamer = None
        self.soft_start = None
        return replace(state, live=False, settling=False)

    def _stop(self, state: HardwareState) -> HardwareState:
        """Hold the arm where it is now: the live stream and playback on the bus end."""
        try:
            if self.bus_run is not None:
                self.bus_run.stop()
            state = self._end_live(state)
        except BusError as exc:
            return self._faulted(state, exc)
        return replace(state, live=False, message="STOP: the arm holds where it is")

    def _mark_torque(self, state: HardwareState, joints, on: bool) -> HardwareState:
        rows = tuple(replace(r, torque=on) if joints is None or r.joint in joints else r
                     for r in state.servos)
        return replace(state, servos=rows)

    # -- ticks -----------------------------------------------------------------------------

    def _stream(self, state: HardwareState, pose: Pose, now: float) -> HardwareState:
        # The soft start runs on driver ticks, as the playback does (see playback_step): a
        # slow frame must not skip part of it.
        step = min(max(now - self._last_stream, 0.0), self.period)
        self._last_stream = now
        target = pose
        if self.soft_start is not None:
            self.soft_start_t += step
            if self.soft_start_t >= self.soft_start.duration and not self._within_a_step(pose):
                # The screen moved on during the soft start (an edit, a scrub): bring the arm
                # there with another one rather than jumping.
                self._plan_soft_start(self.streamer.commanded(), pose)
            if self.soft_start_t < self.soft_start.duration:
                target = self.soft_start.sample(self.soft_start_t)
            else:
                self.soft_start = None
        self.streamer.command(target)
        measured = self.streamer.measured()
        report = self.streamer.report()
        rows = tuple(replace(r, position=float(measured[r.joint])) for r in state.servos)
        state = replace(state, measured=measured, commanded=self.streamer.commanded(),
                        clamps=report.clamps.total, servos=rows,
                        settling=self.soft_start is not None)
        return self._collision_message(state)

    def _collision_message(self, state: HardwareState) -> HardwareState:
        """Say when the stream stops following short of a collision, and when it follows again."""
        stop = self.streamer.collision_stop
        said, self._collision_said = self._collision_said, stop
        if stop is not None and stop != said:
            return replace(state, message=f"live mode: {stop.describe()}")
        if stop is None and said is not None:
            return replace(state, message="live mode: following again")
        return state

    def _poll(self, state: HardwareState, pose: Pose) -> HardwareState:
        """The measured pose, and one servo's health (round robin)."""
        link = self.link
        try:
            measured = link.read_pose(base=pose)
        except BusError:
            measured = state.measured
        state = self._health(state)
        rows = state.servos
        if measured is not None:
            rows = tuple(replace(r, position=float(measured[r.joint])) for r in rows)
        return replace(state, measured=measured, servos=rows)

    def _health(self, state: HardwareState) -> HardwareState:
        """One servo's temperature, load and errors (round robin over the frames)."""
        rows = list(state.servos)
        if rows:
            k = self._poll_index % len(rows)
            self._poll_index += 1
            rows[k] = read_health(self.link, k, rows[k])
        return replace(state, servos=tuple(rows))

    # -- closing ---------------------------------------------------------------------------

    def _let_go(self, lease: PortLease | None) -> None:
        if lease is not None and lease.release is not None:
            lease.release()

    def close(self) -> None:
        """Stop everything, hold the arm, and close the port."""
        if self.bus_run is not None:
            with contextlib.suppress(BusError):
                self.bus_run.stop()
            self.bus_run.done.wait(2.0)
            self.bus_run = None
        if self.streamer is not None:
            with contextlib.suppress(BusError):
                self.streamer.stop(EndAction.HOLD)
            self.streamer = None
        if self.link is not None:
            self.link.close()
            self.link = None
        self._let_go(self.lease)
        self.lease = None
