"""``robopose scan --port PORT``: list every servo that answers: ID, model, firmware, baud rate,
position, limits and hardware error."""

from __future__ import annotations

import argparse
import sys

DEFAULT_BAUDS = (1_000_000,)


def parse_ids(text: str | None) -> list[int] | None:
    from robopose.errors import ConfigError

    if text is None:
        return None
    out: list[int] = []
    for part in text.split(","):
        lo, sep, hi = part.strip().partition("-")
        try:
            first = int(lo)
            last = int(hi) if sep else first
        except ValueError:
            raise ConfigError(f"--ids: expected numbers like 1-20,30, got {part!r}") from None
        if not 0 <= first <= last <= 252:
            raise ConfigError(f"--ids: {part!r} is not within 0..252")
        out.extend(range(first, last + 1))
    return out


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "scan",
        help="list the servos on a bus",
        description="Find every servo answering on PORT (a device, a pty, or a URL such as "
                    "'sim://demo?config=configs/openmanipulator_x.yaml') and print its ID, model, "
                    "firmware, baud rate, position, limits and hardware error. Exit 0 when any "
                    "servo answered, 1 when none did or the port cannot be opened.",
    )
    parser.add_argument("--port", required=True, help="serial port or URL")
    parser.add_argument("--baud", type=int, nargs="+", default=list(DEFAULT_BAUDS), metavar="BPS",
                        help="baud rates to try (default 1000000)")
    parser.add_argument("--protocol", type=int, choices=(1, 2), nargs="+", default=[2],
                        help="protocol(s) to try (default 2)")
    parser.add_argument("--ids", help="IDs to ping one by one, e.g. 1-20,30 (default: broadcast "
                                      "ping on Protocol 2.0, 0-252 on Protocol 1.0)")
    return parser


def run(args: argparse.Namespace) -> int:
    from robopose.drivers.bus import SDK_BAUD_RATES
    from robopose.drivers.scan import scan_iter
    from robopose.errors import BusError, ConfigError, PortLost

    unknown = [b for b in args.baud if b not in SDK_BAUD_RATES]
    if unknown:
        raise ConfigError(f"--baud {unknown[0]}: not a rate dynamixel-sdk can set; choose one of "
                          f"{', '.join(map(str, SDK_BAUD_RATES))}")
    found = []
    try:
        for servo in scan_iter(args.port, args.baud, args.protocol, parse_ids(args.ids)):
            found.append(servo)
            print(servo.format(), flush=True)
    except PortLost as exc:
        print(f"robopose scan: {exc}; {len(found)} servo(s) found before", file=sys.stderr)
        return 1
    except BusError as exc:  # as for play and move: a port that cannot be opened is a fault
        print(f"robopose scan: {exc}", file=sys.stderr)
        return 1
    tried = ", ".join(f"{b} bit/s" for b in args.baud)
    protocols = ", ".join(map(str, args.protocol))
    print(f"{len(found)} servo(s) found on {args.port} ({tried}; protocol {protocols})")
    return 0 if found else 1
