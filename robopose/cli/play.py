"""``robopose play CONFIG ANIMATION``: play an animation on the arm — or, with no port, on the
simulated bus (a dry run that needs no hardware).

This module also holds the wiring the other bus commands (``move``, ``capture``) share: the
port options, and :func:`open_session`, the one place where a simulated bus is built and
handed to the driver as a ``sim://`` URL.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import math
import os
import signal
import sys
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

from robopose.cli.options import MAX_RATE_HZ, MAX_SPEED, MIN_SPEED, rate_argument

if TYPE_CHECKING:  # the bus commands import the driver when they run, not at start-up
    from robopose.drivers import ArmLink
    from robopose.drivers.pacing import Clock
    from robopose.sim import SimBus

EXIT_FAULT = 1
EXIT_INTERRUPTED = 130
_names = itertools.count()


def add_bus_options(parser: argparse.ArgumentParser) -> None:
    """``--port``, ``--dry-run``, ``--virtual``, ``--rate`` and ``--end``, shared by play/move/capture."""
    parser.add_argument("--port", metavar="PORT",
                        help="serial port or URL: /dev/ttyUSB0, a pty, sim://NAME, spy:///dev/ttyUSB0 "
                             "(default: the config's bus.port; without one, the simulated bus)")
    parser.add_argument("--dry-run", action="store_true",
                        help="use the simulated bus even when a port is configured")
    parser.add_argument("--virtual", action="store_true",
                        help="on the simulated bus, run in virtual time: as fast as the computer "
                             "allows instead of in real time")
    parser.add_argument("--rate", type=rate_argument, default=100.0, metavar="HZ",
                        help=f"control rate [Hz] (default 100, at most {MAX_RATE_HZ:g})")
    parser.add_argument("--end", choices=("hold", "release"), default="hold",
                        help="at the end, keep torque on (hold, default) or release it")
    parser.add_argument("--rt-priority", action="store_true",
                        help="run the control loop under the real-time scheduler (Linux, needs "
                             "root or CAP_SYS_NICE): steadier ticks on a busy computer")


@dataclass
class Session:
    """A connected arm: the link, the driver clock, and the simulated bus behind a dry run."""

    link: ArmLink
    clock: Clock
    where: str
    sim_bus: SimBus | None = None



def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def _stop_on_sigterm():
    """Make SIGTERM (``kill``) stop the arm like Ctrl-C does; returns the handler it replaced
    (``None`` off the main thread, where handlers cannot be set)."""
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _interrupt)


@contextlib.contextmanager
def open_session(arm, args: argparse.Namespace) -> Iterator[Session]:
    """Connect to ``arm`` on the port the arguments and config choose; yields a :class:`Session`.

    Without a port (or with ``--dry-run``) a simulated bus is built from the arm, its servos
    resting at the arm's ``rest`` pose, and registered as ``sim://NAME`` for the driver."""
    from robopose.drivers import ArmLink, DynamixelBus, MonotonicClock, raise_priority
    from robopose.errors import BusError

    if getattr(args, "rt_priority", False):
        problem = raise_priority()
        if problem:
            print(f"warning: {problem}", file=sys.stderr)
    port = None if args.dry_run else (args.port or arm.bus.port)
    sim_name = None
    clock: Clock = MonotonicClock()
    sim_bus = None
    latency = None
    if port is None:
        import robopose.sim as sim

        virtual = bool(getattr(args, "virtual", False))
        rest = arm.named_pose("rest").clip(arm.tree).as_dict()
        sim_bus = sim.SimBus.from_arm(arm, joint_values=rest,
                                      clock=sim.VirtualClock() if virtual else sim.RealClock())
        sim_name = f"cli-{os.getpid()}-{next(_names)}"
        port = sim.register(sim_name, sim_bus)
        latency = 1.0  # no USB adapter in front of the simulated bus
        if virtual:
            clock = sim.BusTime(sim_bus)
        where = f"simulated bus ({'virtual' if virtual else 'real'} time)"
    else:
        where = port
        if getattr(args, "virtual", False):
            print("note: --virtual applies to the simulated bus only; this port runs in real time",
                  file=sys.stderr)
    bus = DynamixelBus(port, arm.bus.baudrate, arm.bus.protocol, latency_timer_ms=latency)
    link = ArmLink(arm, bus)
    previous = _stop_on_sigterm()
    try:
        link.connect()
        for warning in bus.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        yield Session(link, clock, where, sim_bus)
    except BusError as exc:
        # Once the port is lost, whatever failed after it failed because of it: say so.
        lost = port_lost(link)
        if lost is not None and lost is not exc:
            raise lost from exc
        raise
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        link.close()
        if sim_name is not None:
            import robopose.sim as sim

            sim.unregister(sim_name)


def port_lost(link):
    """The :class:`~robopose.errors.PortLost` that ended ``link``'s bus, or ``None``."""
    from robopose.errors import PortLost

    lost = link.lost
    return None if lost is None else PortLost(lost.port, lost.detail)


def with_port_loss(report, link):
    """``report`` with the loss of the port as its fault when the port was lost during the run
    (a layer above the bus may have reported the loss as a failure of its own)."""
    from dataclasses import replace

    from robopose.errors import PortLost

    lost = port_lost(link)
    if lost is None or isinstance(report.fault, PortLost):
        return report
    return replace(report, fault=lost)


def report_end(command: str, report) -> int:
    """Print ``report``; a lost port also gets its one line on stderr. Returns the exit code."""
    from robopose.errors import PortLost

    print(report.format())
    if isinstance(report.fault, PortLost):
        print(f"robopose {command}: {report.fault}", file=sys.stderr)
    if report.collision is not None:
        print(f"robopose {command}: refused, {report.collision}", file=sys.stderr)
    if report.fault is not None or report.collision is not None:
        return EXIT_FAULT
    return EXIT_INTERRUPTED if report.interrupted or report.halted else 0


def end_action(args: argparse.Namespace):
    from robopose.drivers import EndAction

    return EndAction(args.end)


class ProgressLine:
    """A one-line progress display on a terminal (phase, time, bar); phase changes only when
    the output is not a terminal."""

    def __init__(self, stream=None, every: int = 10) -> None:
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.every = every
        self._count = 0
        self._phase = None

    def __call__(self, progress) -> None:
        self._count += 1
        if progress.phase is not self._phase:
            if self.tty and self._phase is not None:
                self.stream.write("\n")
            self._phase = progress.phase
            if not self.tty:
                total = "endless" if math.isinf(progress.duration) else f"{progress.duration:.2f} s"
                print(f"{progress.phase.value}: {total}", file=self.stream, flush=True)
        if self.tty and self._count % self.every == 0:
            width = 30
            if math.isinf(progress.duration) or progress.duration <= 0:
                bar = ""
            else:
                done = min(1.0, progress.time / progress.duration)
                bar = "[" + "#" * int(done * width) + "." * (width - int(done * width)) + "]"
            self.stream.write(f"\r{progress.phase.value:<10} {progress.time:7.2f} / "
                              f"{progress.duration:.2f} s {bar}")
            self.stream.flush()

    def close(self) -> None:
        if self.tty and self._phase is not None:
            self.stream.write("\n")
            self.stream.flush()


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "play",
        help="play an animation on the arm (or on the simulated bus)",
        description="Play ANIMATION on the arm of CONFIG: pre-flight check against the servo caps, "
                    "torque on without a jump, a soft start to the first frame, the animation at a "
                    "steady rate, a soft stop to the rest pose; then the statistics. Without a port "
                    "(none given, none in the config) it runs on the simulated bus. Exit 0 when it "
                    "played, 1 on a fault or a motion over the caps, 2 on a bad file.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    parser.add_argument("animation", help="animation file (.yaml)")
    add_bus_options(parser)
    parser.add_argument("--loop", metavar="N", help="play N times, or 'forever' (default: the file's)")
    parser.add_argument("--speed", type=float, default=1.0, metavar="X",
                        help=f"playback speed factor (default 1; 0.5 is half speed; "
                        f"{MIN_SPEED:g}..{MAX_SPEED:g})")
    parser.add_argument("--retime", action="store_true",
                        help="stretch the segments that exceed a servo cap instead of refusing")
    parser.add_argument("--exit", metavar="POSE", default="rest",
                        help="named pose the soft stop blends to (default rest)")
    parser.add_argument("--quiet", action="store_true", help="no progress display")
    return parser


def _loop(text: str | None):
    from robopose.errors import ConfigError, ModelError
    from robopose.motion import Loop

    if text is None:
        return None
    if text == "forever":
        return Loop.infinite()
    try:
        return Loop(count=int(text))
    except (ValueError, ModelError) as exc:
        raise ConfigError(f"--loop must be a whole number ≥ 1 or 'forever', got {text!r}") from exc


def preflight(arm, animation, args: argparse.Namespace):
    """The animation to play after the pre-flight check, or ``None`` when it must not play."""
    from robopose.motion import PathError

    try:
        return _checked(arm, animation, args)
    except PathError as exc:  # a straight line the arm cannot follow: found, nothing moved
        print(f"pre-flight: {exc}", file=sys.stderr)
        print("refusing to play a straight-line segment the arm cannot follow", file=sys.stderr)
        return None


def _checked(arm, animation, args: argparse.Namespace):
    """:func:`preflight`'s checks: collisions, then limits and caps (retimed with --retime)."""
    from robopose.cli.collision_report import refuse_colliding
    from robopose.motion import check, retime

    if refuse_colliding(arm, animation, args.rate):
        return None

    timeline = animation.timeline.scaled(1.0 / args.speed) if args.speed != 1.0 else animation.timeline
    report = check(arm, animation.with_timeline(timeline), args.rate)
    if report.ok:
        for warning in report.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        print(f"pre-flight: ok; {_headroom(report)}")
        return animation
    if not args.retime:
        print(report.format(), file=sys.stderr)
        print("refusing to play a motion over the caps; use --retime to slow the offending "
              "segments down", file=sys.stderr)
        return None
    result = retime(arm, animation.with_timeline(timeline), args.rate)
    if not result.ok:
        print(result.report.format(), file=sys.stderr)
        print("a retime cannot fix this motion (a joint limit or a step)", file=sys.stderr)
        return None
    for s in result.stretched:
        print(f"retime: segment {s.segment} {s.old:.3f} s -> {s.new:.3f} s", file=sys.stderr)
    back = result.timeline.scaled(args.speed) if args.speed != 1.0 else result.timeline
    return animation.with_timeline(back)


def _headroom(report) -> str:
    """The joint closest to its velocity cap, as a share of the cap."""
    best = max((j for j in report.joints if j.velocity_cap), default=None,
               key=lambda j: j.peak_velocity / j.velocity_cap)
    if best is None:
        return "no velocity caps configured"
    return (f"peak speed {best.peak_velocity / best.velocity_cap:.0%} of the cap "
            f"({best.joint}, {best.peak_velocity:.3g} of {best.velocity_cap:.3g} {best.unit}/s)")


def run(args: argparse.Namespace) -> int:
    from robopose.cli import options as checks
    from robopose.config import load_arm
    from robopose.config.animation_file import load_animation
    from robopose.drivers import PlayOptions, Streamer, StreamOptions, play
    from robopose.errors import BusError
    from robopose.motion import Loop
    from robopose.motion.bounds import MAX_CHECK_SAMPLES

    checks.rate(args.rate)
    checks.speed(args.speed)
    arm = load_arm(args.config)
    animation = load_animation(args.animation, arm)
    played = checks.stretched(animation.duration, args.speed)
    checks.count(played, args.rate, MAX_CHECK_SAMPLES, "--rate", "pre-flight samples")
    loop = _loop(args.loop)
    if loop is not None:
        animation = animation.with_loop(loop)
    if animation.loop.forever and args.virtual:
        print("note: the animation loops forever; in virtual time it plays one pass "
              "(give --loop N for more)", file=sys.stderr)
        animation = animation.with_loop(Loop.once())
    animation = preflight(arm, animation, args)
    if animation is None:
        return EXIT_FAULT
    options = PlayOptions(speed=args.speed, end=end_action(args), exit_pose=arm.named_pose(args.exit))
    try:
        with open_session(arm, args) as session:
            total = animation.playback_duration / args.speed
            length = "forever" if math.isinf(total) else f"{total:.2f} s"
            print(f"playing {args.animation} ({length}) on {arm.name} via {session.where} "
                  f"at {args.rate:g} Hz")
            progress = None if args.quiet else ProgressLine()
            streamer = Streamer(session.link, StreamOptions(rate_hz=args.rate), session.clock)
            try:
                report = play(streamer, animation, options, on_progress=progress)
            finally:
                if progress is not None:
                    progress.close()
            report = with_port_loss(report, session.link)
    except BusError as exc:
        print(f"robopose play: {exc}", file=sys.stderr)
        return EXIT_FAULT
    code = report_end("play", report)
    if code == 0:
        print(f"ok: played to the end and stopped at the {args.exit} pose")
    return code
