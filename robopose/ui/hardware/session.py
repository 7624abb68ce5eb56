"""The hardware panel's connection to the bus: the one place in the editor that does bus I/O.

:class:`HardwareSession` carries out the bus effects (:mod:`robopose.ui.effects`) the runner
hands it and returns the panel's next state, once per frame:

- a connection is a :class:`~robopose.drivers.LiveFollower` made by the connector the command
  line passes in (:func:`~robopose.ui.hardware.ports.follow_ports` over
  :func:`robopose.drivers.open_live_follower`), so the ui never builds a bus;
- live mode is that follower: it starts without a jump, runs the soft start on its ticks,
  applies the driver's step rule and its clamps, caps and collision holds, one tick per frame;
  the session only tells it the pose on screen and shows what it measured.
  :meth:`HardwareSession.playback_step` paces the on-screen playback to those ticks;
- the animation plays on the bus through :func:`robopose.drivers.play` on a thread
  (:mod:`robopose.ui.hardware.playback`), and the playhead follows the driver's progress;
- every stop — Esc, a fault, a lost port, a structure edit, a disconnect — goes through one
  path, :meth:`HardwareSession.hold`, the follower's own stop; a
  :class:`~robopose.errors.BusError` the driver raises is shown by name.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable
from dataclasses import replace
from functools import partial

from robopose.drivers import (
    ArmLink,
    FollowOptions,
    LiveFollower,
    Streamer,
    StreamOptions,
    capture_pose,
)
from robopose.drivers import release as release_joints
from robopose.drivers.recorder import RecordBuffer, RecordingEnd, recorded_joints
from robopose.errors import BusError, PortLost, ServoMismatch
from robopose.model import Arm, Pose
from robopose.motion import Animation, PathError, check
from robopose.ui import effects as fx
from robopose.ui.hardware.calibration_session import Calibrator
from robopose.ui.hardware.playback import BusRun
from robopose.ui.hardware.ports import (
    Connection,
    Connector,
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
    ServoRow,
)
from robopose.ui.hardware.status import initial_rows, read_health


def _spawn_thread(work: Callable[[], None]) -> None:
    threading.Thread(target=work, name="robopose-bus-play", daemon=True).start()


def _positions(rows: tuple[ServoRow, ...], measured: Pose) -> tuple[ServoRow, ...]:
    return tuple(replace(r, position=float(measured[r.joint])) for r in rows)


class HardwareSession:
    """Bus I/O for the editor. ``connect`` opens the arm on a port (None: no bus here);
    ``spawn`` starts playback on the bus (a thread by default); ``list_ports`` lists the
    machine's serial ports."""

    def __init__(self, arm: Arm, connect: Connector | None = None,
                 options: HardwareOptions | None = None,
                 list_ports: Callable[[], list[str]] = system_ports,
                 spawn: Callable[[Callable[[], None]], None] = _spawn_thread) -> None:
        self.arm = arm
        self.connect = connect
        self.options = options or HardwareOptions()
        self.list_ports = list_ports
        self.spawn = spawn
        self.connection: Connection | None = None
        self.bus_run: BusRun | None = None
        self.calibrator = Calibrator(self)  # the panel's calibration (its effects, its sampling)
        self._collision_said: object = None  # the collision hold the message last told of
        self._last_poll = -1e9
        self._poll_index = 0
        self.recorder: RecordBuffer | None = None  # the measured motion, while recording

    @property
    def follower(self) -> LiveFollower | None:
        return self.connection.follower if self.connection is not None else None

    @property
    def link(self) -> ArmLink | None:
        return self.connection.follower.link if self.connection is not None else None

    @property
    def streamer(self) -> Streamer | None:
        """The follower's streamer (its statistics), if connected and started."""
        follower = self.follower
        return follower.streamer if follower is not None else None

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
        at all while the soft start brings the arm to the screen. While the animation plays
        on the bus the driver's progress moves the playhead instead."""
        if state.playing:
            return 0.0
        if not state.live:
            return dt
        return 0.0 if state.settling else min(dt, self.period)

    # -- the frame -------------------------------------------------------------------------

    def run(self, state: HardwareState, pose: Pose, now: float,
            animation: Animation | None = None, arm: Arm | None = None) -> HardwareState:
        """Carry out ``state``'s bus effects, then one tick: the follower follows ``pose`` in
        live mode, else the servos are polled; ``now`` [s] is the app's clock, ``animation``
        what PLAY plays, ``arm`` the arm as edited now (taken up at the next connect, never
        under a connected link)."""
        if arm is not None and self.connection is None:
            self.arm = arm
        effects, state = state.effects, replace(state, effects=())
        if any(isinstance(e, fx.Hold) for e in effects):  # before anything else this frame
            state = replace(self._end_recording(self.hold(state)),
                            message="STOP: the arm holds where it is")
        for effect in effects:
            if not isinstance(effect, fx.Hold):
                state = self._guarded(state, partial(self._do, effect=effect, pose=pose,
                                                     now=now, animation=animation))
        state = self.calibrator.tick(state)
        if self.bus_run is not None:
            state, finished, fault = self.bus_run.poll(state)
            if finished:
                self.bus_run = None
                if fault is not None:
                    state = self._faulted(state, fault)
        follower, link = self.follower, self.link
        if follower is None or link is None:
            return state
        if pose.names != self.arm.tree.names:  # the structure was edited while connected
            if state.live:
                state = replace(self.hold(state), message="live mode stopped: the joint "
                                "structure changed; disconnect and connect again (F10)")
            # What the servos measured is a pose of the old joints, not of the tree on screen.
            return replace(state, measured=None, commanded=None)
        return self._connected_tick(state, follower, link, pose, now)

    def _connected_tick(self, state: HardwareState, follower: LiveFollower, link: ArmLink,
                        pose: Pose, now: float) -> HardwareState:
        """One tick of a connected session whose arm is the one on screen."""
        due = self.bus_run is None and now - self._last_poll >= self.options.poll_s
        if due:
            self._last_poll = now
        if state.live:
            state = self._guarded(state, lambda s: self._follow(s, follower, pose, now))
            state = self._health(state, link) if due and state.live else state
        elif due:
            state = self._poll(state, link, pose)
        if self.recorder is not None:
            state = self._record(state, link, pose, now)
        # Polls take a silent servo in their stride; a lost port ends the connection.
        if self.link is not None and link.lost is not None:
            state = self._faulted(state, link.lost)
        return state

    def _guarded(self, state: HardwareState,
                 work: Callable[[HardwareState], HardwareState]) -> HardwareState:
        try:
            return work(state)
        except BusError as exc:
            return self._faulted(state, exc)

    # -- the one stop ----------------------------------------------------------------------

    def hold(self, state: HardwareState) -> HardwareState:
        """Every servo holds where it is: playback on the bus halts, live mode ends. The one
        stop path (Esc, a fault, a structure edit, a disconnect, closing)."""
        error: BusError | None = None
        if self.bus_run is not None:
            try:
                self.bus_run.stop()
            except BusError as exc:
                error = exc
        if self.follower is not None:
            error = self.follower.stop() or error
        state = replace(state, live=False, settling=False)
        return self._faulted(state, error) if error is not None else state

    def _faulted(self, state: HardwareState, exc: BusError) -> HardwareState:
        """The driver stopped the arm (or could not talk to it): following ends, named. A lost
        port (whatever error a layer above the bus made of it) also ends the connection."""
        lost = self.link.lost if self.link is not None else None
        state = self._end_recording(state, lost)  # what was recorded is kept
        if self.follower is not None:
            self.follower.stop()  # held already when the driver raised; idempotent
        link = self.link
        if link is not None and link.lost is not None:
            lost = link.lost
            self.close()
            return replace(state, live=False, settling=False, playing=False,
                           status=LinkStatus.DISCONNECTED, fault=str(lost),
                           message=f"stopped: {lost}; connect again once it is back")
        status = LinkStatus.FAULTED if link is not None else LinkStatus.DISCONNECTED
        return replace(state, live=False, settling=False, status=status, fault=str(exc),
                       message=f"stopped: {str(exc).splitlines()[0]}")

    # -- bus effects -----------------------------------------------------------------------

    def _do(self, state: HardwareState, effect: fx.BusEffect, pose: Pose, now: float,
            animation: Animation | None) -> HardwareState:
        if isinstance(effect, fx.Calibrate):
            return self.calibrator.do(state, effect)
        match effect:
            case fx.ListPorts():
                ports = (SIM_PORT, *self.list_ports())
                return replace(state, ports=ports, message=f"{len(ports) - 1} serial port(s) found")
            case fx.Connect(port):
                return self._connect(state, port or state.port)
            case fx.Disconnect():
                state = self._end_recording(state)
                self.close()
                return replace(state, status=LinkStatus.DISCONNECTED, live=False, settling=False,
                               servos=(), measured=None, commanded=None, taught=(),
                               playing=False, message="disconnected")
        follower, link = self.follower, self.link
        if follower is None or link is None:
            return replace(state, message="not connected")
        if isinstance(effect, fx.Live):
            return self._start_live(state, follower, pose, now) if effect.on else self.hold(state)
        if self.bus_run is not None:
            return replace(state, message="the animation is playing on the bus; stop it first")
        match effect:
            case fx.Torque(on, joints):
                state = self.hold(state)
                if on:
                    link.torque_on(joints)
                else:
                    link.torque_off(joints)
                return self._mark_torque(state, joints, on)
            case fx.ReleaseServos(joints):
                state = self.hold(state)
                released = tuple(release_joints(link, joints))
                state = self._mark_torque(state, None, True)
                return replace(self._mark_torque(state, released, False), taught=released,
                               message="teach: move " + ", ".join(released) + " by hand")
            case fx.CaptureMeasured(target):
                measured = capture_pose(link, base=pose, joints=state.taught or None)
                return replace(state, captured=Captured(measured, target), measured=measured,
                               message="captured the measured pose")
            case fx.RecordMotion(on):
                return self._start_recording(state, link) if on else self._end_recording(state)
            case fx.PlayOnServos():
                return self._play(state, follower, animation)
        return state

    def _connect(self, state: HardwareState, port: str) -> HardwareState:
        self.close()
        if self.connect is None:
            return replace(state, check=("The bus is not available here.",),
                           message="no bus here")
        o = self.options
        options = FollowOptions(StreamOptions(rate_hz=o.rate_hz, watchdog_s=o.watchdog_s),
                                transition_speed=o.transition_speed)
        try:
            self.connection = self.connect(self.arm, port, options)
        except PortLost as exc:  # the check failed because the port went away
            return replace(state, check=(f"Lost {port}: {exc}",), message="connect failed")
        except ServoMismatch as exc:
            return replace(state, check=describe_mismatch(exc), message="connect check failed")
        except (BusError, OSError) as exc:
            return replace(state, check=(f"Could not open {port}: {exc}",),
                           message="connect failed")
        link = self.connection.follower.link
        self._last_poll = -1e9
        return replace(state, status=LinkStatus.CONNECTED, port=port, fault=None,
                       check=describe_check(port, link), servos=initial_rows(link), taught=(),
                       message=f"connected to {port}")

    def _start_live(self, state: HardwareState, follower: LiveFollower, pose: Pose,
                    now: float) -> HardwareState:
        present = follower.start(pose.clip(self.arm.tree), now)
        state = self._mark_torque(state, None, True)
        return replace(state, live=True, settling=True, taught=(), fault=None,
                       status=LinkStatus.CONNECTED, measured=present)

    def _play(self, state: HardwareState, follower: LiveFollower,
              animation: Animation | None) -> HardwareState:
        if animation is None or animation.duration <= 0.0:
            return replace(state, message="nothing to play: add two key frames")
        if animation.tree.names != self.arm.tree.names:
            return replace(state, message="the animation is for another joint structure; "
                           "reconnect first")
        try:
            report = check(self.arm, animation)
        except PathError as exc:  # as robopose play: a line the arm cannot follow does not go out
            return replace(state, message=f"pre-flight: {exc}")
        if not report.ok:  # as robopose play: a motion over the caps does not go out
            return replace(state, message=f"pre-flight: {len(report.excesses)} excess(es) "
                           "over the caps; Ctrl+R retimes them")
        state = self.hold(state)
        self.bus_run = BusRun(follower.link, animation, self.options, follower.clock, self.spawn)
        return replace(state, playing=True, play_time=None, stats=(), fault=None,
                       message="playing the animation on the bus")

    def _mark_torque(self, state: HardwareState, joints: tuple[str, ...] | None,
                     on: bool) -> HardwareState:
        rows = tuple(replace(r, torque=on) if joints is None or r.joint in joints else r
                     for r in state.servos)
        return replace(state, servos=rows)

    # -- ticks -----------------------------------------------------------------------------

    def _follow(self, state: HardwareState, follower: LiveFollower, pose: Pose,
                now: float) -> HardwareState:
        follower.target(pose.clip(self.arm.tree))
        follower.tick(now)
        measured = follower.measured()
        state = replace(state, measured=measured, commanded=follower.commanded(),
                        clamps=follower.report().clamps.total,
                        servos=_positions(state.servos, measured), settling=follower.settling)
        return self._collision_message(state, follower)

    def _collision_message(self, state: HardwareState, follower: LiveFollower) -> HardwareState:
        """Say when the stream stops following short of a collision, and when it follows again."""
        stop = follower.collision_stop
        said, self._collision_said = self._collision_said, stop
        if stop is not None and stop != said:
            return replace(state, message=f"live mode: {stop.describe()}")
        if stop is None and said is not None:
            return replace(state, message="live mode: following again")
        return state

    def _poll(self, state: HardwareState, link: ArmLink, pose: Pose) -> HardwareState:
        """The measured pose, and one servo's health (round robin)."""
        try:
            measured: Pose | None = link.read_pose(base=pose)
        except BusError:
            measured = state.measured
        state = self._health(state, link)
        rows = state.servos if measured is None else _positions(state.servos, measured)
        return replace(state, measured=measured, servos=rows)

    def _health(self, state: HardwareState, link: ArmLink) -> HardwareState:
        """One servo's temperature, load and errors (round robin over the frames)."""
        rows = list(state.servos)
        if rows:
            k = self._poll_index % len(rows)
            self._poll_index += 1
            rows[k] = read_health(link, k, rows[k])
        return replace(state, servos=tuple(rows))

    # -- recording -------------------------------------------------------------------------

    def _start_recording(self, state: HardwareState, link: ArmLink) -> HardwareState:
        if self.recorder is None:
            self.recorder = RecordBuffer(recorded_joints(link))
        return replace(state, recording=True, record_samples=0, record_seconds=0.0,
                       recorded=None, message="recording: move the arm; F9 ends it")

    def _record(self, state: HardwareState, link: ArmLink, pose: Pose,
                now: float) -> HardwareState:
        """One sample a frame of the measured pose: live mode reads it as it streams; else
        the arm is read (a silent servo: no sample this frame)."""
        recorder = self.recorder
        measured = state.measured if state.live else None
        if recorder is None:
            return state
        if measured is None:
            try:
                measured = link.read_pose(base=pose)
            except BusError:
                return state
            state = replace(state, measured=measured, servos=_positions(state.servos, measured))
        clipped = measured.clip(self.arm.tree)
        recorder.add(now, [clipped[j] for j in recorder.joints])
        return replace(state, record_samples=len(recorder), record_seconds=recorder.duration)

    def _end_recording(self, state: HardwareState, lost: PortLost | None = None) -> HardwareState:
        """The recording ends (kept in ``recorded`` for the timeline); nothing when none runs."""
        recorder, self.recorder = self.recorder, None
        if recorder is None:
            return state
        end = RecordingEnd.PORT_LOST if lost is not None else RecordingEnd.STOPPED
        recording = recorder.recording(end, lost)
        if recording.samples < 2:
            return replace(state, recording=False, message="recording ended: too short to key")
        return replace(state, recording=False, recorded=recording,
                       message=f"recorded {recording.duration:.1f} s ({recording.samples} samples)")

    # -- closing ---------------------------------------------------------------------------

    def close(self) -> None:
        """Stop everything, hold the arm, and close the port."""
        self.calibrator.close()  # torque back as it was before a calibration
        if self.bus_run is not None:
            with contextlib.suppress(BusError):
                self.bus_run.stop()
            self.bus_run.done.wait(2.0)
            self.bus_run = None
        self.recorder = None
        connection, self.connection = self.connection, None
        if connection is not None:
            connection.close()
