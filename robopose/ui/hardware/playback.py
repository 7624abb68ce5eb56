"""Playing the animation on the bus from the editor: :func:`robopose.drivers.play` on a thread.

The editor keeps drawing while the driver paces the bus; the latest progress (phase, time,
measured pose) and, at the end, the driver's statistics are picked up once per frame. A stop
from the editor goes through :meth:`robopose.drivers.Streamer.stop`, which is safe from any
thread and holds the arm in the tick it lands in. The stop is sticky, so one pressed before the
playback thread got going makes :func:`~robopose.drivers.play` refuse to move at all.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import replace

from robopose.drivers import (
    ArmLink,
    Clock,
    EndAction,
    Phase,
    PlaybackReport,
    PlayOptions,
    Progress,
    Streamer,
    StreamOptions,
    play,
)
from robopose.errors import BusError
from robopose.motion import Animation
from robopose.ui.hardware.state import HardwareOptions, HardwareState


class BusRun:
    """One run of ``animation`` on ``link``'s arm, started by ``spawn`` (a thread, or inline
    in tests that run the simulated bus in virtual time)."""

    def __init__(self, link: ArmLink, animation: Animation, options: HardwareOptions,
                 clock: Clock | None, spawn: Callable[[Callable[[], None]], None]) -> None:
        self.streamer = Streamer(link, StreamOptions(rate_hz=options.play_rate_hz), clock)
        self.streamer.start(base=animation.first_pose.clip(link.arm.tree))
        self.progress: Progress | None = None
        self.report: PlaybackReport | None = None
        self.animation_time: float | None = None  # [s] the driver's last tick in the animation
        self.error: BaseException | None = None
        self.done = threading.Event()
        play_options = PlayOptions(transition_speed=options.transition_speed)

        def on_progress(p: Progress) -> None:
            self.progress = p
            if p.phase is Phase.ANIMATION:
                self.animation_time = p.time

        def work() -> None:
            try:
                self.report = play(self.streamer, animation, play_options, on_progress)
            except BaseException as exc:  # picked up by poll(), never lost on the thread
                self.error = exc
            finally:
                self.done.set()

        spawn(work)

    def stop(self) -> None:
        """Hold the arm where it is now; the run ends at its next tick."""
        self.streamer.stop(EndAction.HOLD)

    def poll(self, state: HardwareState) -> tuple[HardwareState, bool, BusError | None]:
        """``state`` with the latest progress; whether the run ended, and its fault if any."""
        p = self.progress
        if p is not None:
            rows = tuple(replace(r, position=float(p.measured[r.joint])) for r in state.servos)
            state = replace(state, measured=p.measured, servos=rows, play_time=self.animation_time,
                            progress=f"{p.phase.value} {p.time:.2f} / {p.duration:.2f} s")
        if not self.done.is_set():
            return state, False, None
        state = replace(state, playing=False, progress="")  # the playhead stays where it got
        if self.error is not None:
            if isinstance(self.error, BusError):
                return state, True, self.error
            raise self.error
        report = self.report
        assert report is not None  # the run ended without an error
        state = replace(state, stats=tuple(report.format().splitlines()),
                        clamps=report.stream.clamps.total,
                        message=_outcome(report))
        return state, True, report.fault


def _outcome(report: PlaybackReport) -> str:
    """The status line for a finished run."""
    if report.collision is not None:
        return f"refused: {report.collision}; the arm did not move"
    if report.refused:
        return "stopped before the playback began; the arm did not move"
    return "played on the bus" + (" (stopped)" if report.halted else "")
