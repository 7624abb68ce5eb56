"""``robopose record CONFIG --out ANIM``: record a motion by hand and keep it as key frames.

The chosen joints are released (the others hold), the measured positions are read at the
bus rate until Enter, Ctrl+C or ``--duration``, then reduced to key frames per joint within
the tolerance (:func:`robopose.motion.reduce_keys`) and written as an animation that names the
config. A port lost mid-recording keeps what was recorded before it, and exits 1.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import threading
from pathlib import Path

from robopose.cli.paths import positive, require_folder
from robopose.cli.play import EXIT_FAULT, add_bus_options, open_session


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "record",
        help="record a motion moved by hand and save it as an animation",
        description="Release torque on some joints (--joints, default all), record the measured "
                    "motion at --rate until Enter, Ctrl+C or --duration, reduce it to key frames "
                    "within --tolerance per joint, and write the animation to --out.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    add_bus_options(parser)
    parser.add_argument("--out", required=True, metavar="ANIM", help="animation file to write")
    parser.add_argument("--joints", help="comma-separated joints to release (default: all)")
    parser.add_argument("--tolerance", type=positive("degrees"), default=0.5, metavar="DEG",
                        help="the most a revolute joint's keys may stray from the recording "
                             "[degrees] (default 0.5)")
    parser.add_argument("--tolerance-mm", type=positive("millimetres"), default=0.5, metavar="MM",
                        help="the same for a prismatic joint [mm] (default 0.5)")
    parser.add_argument("--duration", type=positive("seconds"), metavar="S",
                        help="stop after S seconds (default: on Enter or Ctrl+C)")
    return parser


def _stop_on_enter(stop: threading.Event) -> None:
    """Set ``stop`` on a line of standard input (Enter), from a daemon thread. The end of the
    input stops nothing: then Ctrl+C or the duration does."""

    def wait() -> None:
        try:
            line = sys.stdin.readline()
        except (OSError, ValueError):  # no usable input
            return
        if line:
            stop.set()

    threading.Thread(target=wait, name="record-enter", daemon=True).start()


class _Progress:
    """``recording 3.5 s (351 samples)`` on a terminal's stderr, twice a second [s of recording]."""

    def __init__(self) -> None:
        self.samples = 0
        self.next = 0.0

    def __call__(self, t: float, values) -> None:
        self.samples += 1
        if t >= self.next:
            self.next = t + 0.5
            sys.stderr.write(f"\rrecording {t:.1f} s ({self.samples} samples) ")
            sys.stderr.flush()


def _summary(recording, reduction, tree, rate_hz: float) -> list[str]:
    lines = [f"recorded {recording.duration:.2f} s: {recording.samples} samples at {rate_hz:g} Hz "
             f"({recording.end.value})"]
    if recording.missed:
        lines.append(f"{recording.missed} tick(s) read nothing (a servo silent) and were skipped")
    keys = ", ".join(f"{n} {k}" for n, k in zip(reduction.joints, reduction.keys))
    lines.append(f"keys kept per joint: {keys} ({len(reduction.timeline)} key frames)")
    worst = []
    for name, error in zip(reduction.joints, reduction.worst):
        prismatic = tree.joint(name).kind.value == "prismatic"
        worst.append(f"{name} {error * 1e3:.3f} mm" if prismatic else
                     f"{name} {math.degrees(error):.3f}°")
    lines.append("worst error: " + ", ".join(worst))
    return lines


def run(args: argparse.Namespace) -> int:
    from robopose.config import load_arm
    from robopose.config.animation_save import save_animation
    from robopose.drivers import EndAction, RecordingEnd, record, release
    from robopose.errors import BusError
    from robopose.motion import Animation, joint_tolerances, reduce_keys

    out = require_folder(args.out, "--out")
    arm = load_arm(args.config)
    joints = [j.strip() for j in args.joints.split(",") if j.strip()] if args.joints else None
    stop = threading.Event()
    try:
        with open_session(arm, args) as session:
            link = session.link
            released = release(link, joints)
            until = f"for {args.duration:g} s" if args.duration else "until Enter or Ctrl+C"
            print(f"released {', '.join(released)} on {session.where}; move them by hand; "
                  f"recording {until}", flush=True)
            _stop_on_enter(stop)
            progress = _Progress() if sys.stderr.isatty() else None
            try:
                recording = record(link, session.clock, rate_hz=args.rate,
                                   duration=args.duration, stop=stop, on_sample=progress)
            finally:
                if progress is not None:
                    sys.stderr.write("\n")
                # Goal := Present first: holds where it was left. Not on a lost port: nothing
                # more may be sent to it.
                if EndAction(args.end) is EndAction.HOLD and link.lost is None:
                    link.torque_on(released)
    except BusError as exc:
        print(f"robopose record: {exc}", file=sys.stderr)
        return EXIT_FAULT
    if not recording.samples:
        print("robopose record: nothing was recorded; no file written", file=sys.stderr)
        return EXIT_FAULT
    tolerance = joint_tolerances(arm.tree, recording.joints, math.radians(args.tolerance),
                                 args.tolerance_mm * 1e-3)
    reduction = reduce_keys(arm.tree, recording.joints, recording.times, recording.values,
                            tolerance)
    config = Path(args.config)
    arm_path = Path(os.path.relpath(os.path.abspath(config), os.path.abspath(out.parent)))
    save_animation(Animation(arm_path, reduction.timeline), out)
    for line in _summary(recording, reduction, arm.tree, args.rate):
        print(line)
    print(f"wrote {out}")
    if recording.end is RecordingEnd.PORT_LOST:
        print(f"robopose record: {recording.lost}; kept the {recording.duration:.2f} s recorded "
              f"before it in {out}", file=sys.stderr)
        return EXIT_FAULT
    return 0
