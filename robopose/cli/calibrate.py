"""``robopose calibrate CONFIG --port PORT``: measure offsets, limits and directions by hand.

The person is guided in the terminal; the steps themselves are
:class:`robopose.drivers.calibration.CalibrationSession`. ``--adopt`` and ``--clear`` reconcile
the servos' own calibration registers with the config instead
(:mod:`robopose.drivers.calibration_frames`). The result goes into CONFIG as targeted edits:
comments, order and every number not calibrated stay as written. Ctrl+C (or the end of the
input) at any step leaves torque as it was and writes nothing.
"""

from __future__ import annotations

import argparse
import math
import os
import select
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robopose.drivers.calibration_frames import SpecChange

EXIT_FAULT = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
SAMPLE_PERIOD = 0.02  # [s] between readings while the joints are moved through their range


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "calibrate",
        help="measure the arm's offsets, limits and directions, or adopt servo-side calibration",
        description="Guide a person through calibrating the arm of CONFIG on PORT: torque off, the "
                    "zero pose (offsets), each joint through its whole range (limits, pulled in by "
                    "--margin), each joint a little in its positive direction (directions). The "
                    "result is written into CONFIG, keeping everything else as written. --adopt "
                    "takes the servos' own Homing Offset, Drive Mode reverse bit and operating mode "
                    "into the config; --clear zeroes those registers and moves their effect into "
                    "the config's offset and direction. Ctrl+C writes nothing.",
    )
    parser.add_argument("config", help="arm config file (.yaml)")
    parser.add_argument("--port", required=True, help="serial port or URL (e.g. /dev/ttyUSB0, sim://NAME)")
    parser.add_argument("--margin", type=float, default=2.0, metavar="DEG",
                        help="pull each measured limit in by DEG degrees of servo rotation (default 2)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--adopt", action="store_true",
                       help="take the servos' own calibration registers into the config")
    group.add_argument("--clear", action="store_true",
                       help="zero the servos' calibration registers and move their effect into the config")
    return parser


class LineInput:
    """Lines from standard input, with a wait that can do work until Enter is pressed."""

    def __init__(self, stream=None) -> None:
        self.fd = (stream or sys.stdin).fileno()
        self.buffer = b""
        self.closed = False

    def _fill(self, timeout: float | None) -> None:
        if b"\n" in self.buffer or self.closed:
            return
        ready, _, _ = select.select([self.fd], [], [], timeout)
        if ready:
            chunk = os.read(self.fd, 4096)
            if chunk:
                self.buffer += chunk
            else:
                self.closed = True

    def line_ready(self, timeout: float) -> bool:
        """Whether a line (or the end of the input) arrived within ``timeout`` [s]."""
        self._fill(timeout)
        return b"\n" in self.buffer or self.closed

    def readline(self) -> str:
        """The next line; :class:`EOFError` at the end of the input."""
        while b"\n" not in self.buffer and not self.closed:
            self._fill(None)
        if b"\n" not in self.buffer:
            raise EOFError
        line, self.buffer = self.buffer.split(b"\n", 1)
        return line.decode(errors="replace")


def _say(text: str) -> None:
    print(text, flush=True)


def _guided(arm, bus, margin_deg: float):
    """The three steps, prompting on stdout and reading Enter from stdin; returns the result."""
    from robopose.drivers.calibration import CalibrationError, CalibrationSession, positive_sense

    lines = LineInput()
    session = CalibrationSession(arm, bus, math.radians(margin_deg))
    try:
        session.begin()
        _say(f"Torque is off on {len(session.specs)} servo(s) of {arm.name}: support the arm.")
        _say("Step 1 of 3: put the arm in its zero pose and press Enter.")
        lines.readline()
        session.capture_zero()
        while True:
            _say("Step 2 of 3: move each joint through its whole range, then press Enter.")
            while not lines.line_ready(SAMPLE_PERIOD):
                session.sample()
            lines.readline()
            try:
                session.finish_range()
                break
            except CalibrationError as exc:
                _say(f"  {exc}")
        _say("Step 3 of 3: move each joint a little in its positive direction, then press Enter:")
        for spec in session.specs:
            _say(f"  {spec.joint}: {positive_sense(arm.tree.joint(spec.joint))}")
        lines.readline()
        session.capture_direction()
        if session.unmoved:
            _say(f"  did not move, direction kept: {', '.join(session.unmoved)}")
        return session.result()
    finally:
        for problem in session.close():
            _say(f"warning: {problem}")


def write_changes(config: str | Path, changes: Sequence[SpecChange]) -> int:
    """Write what changed into ``config`` as targeted edits (everything else kept as written,
    the result checked to load before the atomic write); returns how many values were set."""
    from robopose.config.config_edits import set_config_values

    values: dict[str | tuple, object] = {
        ("servos", c.joint, key): value for c in changes for key, value in c.values().items()}
    if values:
        set_config_values(config, values)
    return len(values)


def run(args: argparse.Namespace) -> int:
    from robopose.config import load_arm
    from robopose.drivers import DynamixelBus
    from robopose.drivers.calibration_frames import adopt, clear
    from robopose.errors import BusError, ConfigError

    if not (math.isfinite(args.margin) and 0 <= args.margin <= 45):
        raise ConfigError(f"--margin {args.margin:g}: expected degrees in 0..45")
    arm = load_arm(args.config)
    bus = DynamixelBus(args.port, arm.bus.baudrate, arm.bus.protocol)
    try:
        with bus:
            if args.adopt or args.clear:
                changes = adopt(arm, bus) if args.adopt else clear(arm, bus)
            else:
                changes = _guided(arm, bus, args.margin)
    except (KeyboardInterrupt, EOFError):
        print(f"robopose calibrate: interrupted; torque as it was, {args.config} unchanged",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    except BusError as exc:
        print(f"robopose calibrate: {exc}", file=sys.stderr)
        return EXIT_FAULT
    _say("Calibration:")
    for change in changes:
        for line in change.describe():
            _say(f"  {line}")
    try:
        written = write_changes(args.config, changes)
    except ConfigError as exc:  # e.g. a named pose outside the measured limits
        print(f"robopose calibrate: not written, {args.config} unchanged: {exc}", file=sys.stderr)
        for change in changes:
            for key, value in change.values().items():
                print(f"  servos.{change.joint}.{key}: {value}", file=sys.stderr)
        return EXIT_BAD_INPUT
    _say(f"wrote {written} value(s) into {args.config}" if written else
         f"{args.config} already holds this calibration")
    return 0
