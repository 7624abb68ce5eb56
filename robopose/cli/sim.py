"""``robopose sim CONFIG``: serve a simulated servo bus on a pseudo-terminal.

The first line printed is the device path (e.g. ``/dev/pts/5``); any Dynamixel program opens it
with the unmodified dynamixel-sdk ``PortHandler``. Runs until Ctrl-C or SIGTERM.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading


def _mute(text: str) -> tuple[int, float | None]:
    servo, _, at = text.partition("@")
    try:
        return int(servo), (float(at) if at else None)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected ID or ID@SECONDS, got {text!r}") from None


def _hardware_error(text: str) -> tuple[int, str, float | None]:
    head, _, at = text.partition("@")
    servo, _, kind = head.partition(":")
    try:
        return int(servo), kind or "overload", (float(at) if at else None)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected ID:KIND[@SECONDS] (KIND overload, overheating, input-voltage), got {text!r}"
        ) from None


def _fraction(text: str) -> float:
    value = float(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a fraction 0..1, got {text}")
    return value


def _return_delay(text: str) -> int:
    """Return Delay Time [2 µs units]: the register holds 0..254."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if not 0 <= value <= 254:
        raise argparse.ArgumentTypeError(f"expected a whole number 0..254 (2 µs units), got {text!r}")
    return value


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "sim",
        help="serve a simulated Dynamixel bus on a pseudo-terminal",
        description="Build the arm's servos (IDs, models, baud rate, protocol from the config) and "
        "serve them on a pseudo-terminal. The first output line is the device path. Runs until "
        "interrupted.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    parser.add_argument("--link", metavar="PATH", help="also make a symlink to the device at PATH")
    timing = parser.add_mutually_exclusive_group()
    timing.add_argument("--realtime", dest="realtime", action="store_true", default=True,
                        help="hold each reply for its wire time at the baud rate (default)")
    timing.add_argument("--virtual", dest="realtime", action="store_false",
                        help="answer at once; servo time advances by each transaction's wire time")
    parser.add_argument("--pose", metavar="NAME", help="start the servos at this named pose")
    parser.add_argument("--return-delay", type=_return_delay, metavar="UNITS",
                        help="Return Delay Time of every servo [2 µs units, default 250]")
    parser.add_argument("--drop", type=_fraction, default=0.0, metavar="F",
                        help="share of replies that never arrive")
    parser.add_argument("--corrupt", type=_fraction, default=0.0, metavar="F",
                        help="share of replies with one byte flipped")
    parser.add_argument("--mute", type=_mute, action="append", default=[], metavar="ID[@T]",
                        help="servo ID stops answering (from T seconds on); repeatable")
    parser.add_argument("--hardware-error", type=_hardware_error, action="append", default=[],
                        metavar="ID:KIND[@T]",
                        help="raise a hardware error (overload, overheating, input-voltage) on a "
                        "servo, now or at T seconds; repeatable")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random faults")
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="log every transaction (-vv: with hex dumps)")
    return parser


def run(args: argparse.Namespace) -> int:
    from robopose.config import load_arm
    from robopose.sim import Faults, RealClock, SimBus, VirtualClock
    from robopose.sim.describe import describe
    from robopose.sim.pty_server import PtyServer

    arm = load_arm(args.config)
    faults = Faults(drop=args.drop, corrupt=args.corrupt, seed=args.seed)
    values = arm.named_pose(args.pose) if args.pose else None
    bus = SimBus.from_arm(arm, joint_values=values, return_delay=args.return_delay,
                          faults=faults, clock=RealClock() if args.realtime else VirtualClock())
    for servo_id, at in args.mute:
        bus[servo_id]  # an unknown ID fails here, listing the known ones
        bus.mute(servo_id, at)
    for servo_id, kind, at in args.hardware_error:
        try:
            bus.raise_hardware_error(servo_id, kind, at)
        except ValueError as exc:
            print(f"robopose sim: {exc}", file=sys.stderr)
            return 2
    log = None
    if args.verbose:
        def log(record) -> None:
            print(describe(record, hex_dump=args.verbose > 1), file=sys.stderr, flush=True)

    stop = threading.Event()
    previous = signal.signal(signal.SIGTERM, lambda *_: stop.set())
    server = PtyServer(bus, realtime=args.realtime, link=args.link, log=log)
    try:
        server.start()
        print(server.path, flush=True)
        mode = "real time" if args.realtime else "virtual time"
        ids = ", ".join(str(i) for i in bus.ids)
        print(f"serving {arm.name}: servos {ids} at {arm.bus.baudrate} bit/s, protocol "
              f"{arm.bus.protocol}, {mode}" + (f", link {args.link}" if args.link else ""),
              flush=True)
        while not stop.wait(0.2):
            if server.error is not None:
                raise server.error
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
        signal.signal(signal.SIGTERM, previous)
    return 0
