"""``robopose init --port PORT --out CONFIG``: start an arm config from the servos on a bus.

The bus is scanned (:func:`robopose.drivers.scan.scan_iter`); each servo becomes one joint
(matched to a URDF's movable joints by ``--joint NAME=ID`` and then in order), with its ID,
model, the bus's protocol and baud rate, limits from its Min/Max Position Limit registers and
a velocity cap from its Velocity Limit. What only the user knows is left as commented
placeholders (the kinematics without a URDF; offsets and directions: ``robopose calibrate``).
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robopose.drivers.registers import RegisterTable
    from robopose.drivers.scan import FoundServo
    from robopose.model import ServoModel

LIMIT_DECIMALS = 4  # [rad] limits are written rounded inward
PLACEHOLDER_LINK = 0.1  # [m] the length written for each link until the user measures it


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "init",
        help="write a starting arm config from the servos on a bus",
        description="Scan PORT and write CONFIG with one joint per servo found (named after a "
                    "URDF's joints when --urdf is given: by --joint NAME=ID, then in order), the "
                    "servos' IDs, models, protocol and baud rate, limits from their position limit "
                    "registers and velocity caps from their Velocity Limit. Placeholders mark what "
                    "the servos cannot tell (link lengths and axes without a URDF; offsets and "
                    "directions: run robopose calibrate). Refuses to overwrite CONFIG unless --force.",
    )
    parser.add_argument("--port", required=True, help="serial port or URL")
    parser.add_argument("--out", required=True, metavar="CONFIG", help="the config file to write")
    parser.add_argument("--urdf", metavar="FILE", help="the arm's URDF: joints are named after its own")
    parser.add_argument("--joint", action="append", default=[], metavar="NAME=ID",
                        help="give the servo with ID to joint NAME (repeatable); the rest go in order")
    parser.add_argument("--baud", type=int, nargs="+", default=[1_000_000], metavar="BPS",
                        help="baud rates to try (default 1000000)")
    parser.add_argument("--protocol", type=int, choices=(1, 2), nargs="+", default=[2],
                        help="protocol(s) to try (default 2)")
    parser.add_argument("--ids", help="IDs to ping one by one, e.g. 1-20 (default: broadcast ping "
                                      "on Protocol 2.0, 0-252 on Protocol 1.0)")
    parser.add_argument("--name", help="the arm's name (default: the URDF's, else the file name)")
    parser.add_argument("--force", action="store_true", help="overwrite CONFIG if it exists")
    return parser


def _flow(value) -> str:
    """A plain value as one line of YAML."""
    import yaml

    return yaml.safe_dump([value], default_flow_style=True, width=1 << 20).strip()[1:-1]


def _inward(lo: float, hi: float) -> tuple[float, float]:
    scale = 10 ** LIMIT_DECIMALS
    return math.ceil(lo * scale) / scale, math.floor(hi * scale) / scale


def _range(servo: FoundServo, model: ServoModel) -> tuple[float, float] | None:
    """The joint range [rad] the servo's position limit registers allow (offset 0, direction 1),
    or ``None`` when they do not bound it (extended modes, unread)."""
    registers = servo.registers
    if servo.min_limit is None or servo.max_limit is None or \
            (registers is not None and registers.multi_turn):
        return None
    step = model.rad_per_tick
    return _inward((servo.min_limit - model.zero_tick) * step, (servo.max_limit - model.zero_tick) * step)


def _velocity(servo: FoundServo, table: RegisterTable) -> float | None:
    """The Velocity Limit register as a cap [rad/s], rounded down; ``None`` without one."""
    if not servo.velocity_limit or not table.velocity_unit:
        return None
    rad_s = servo.velocity_limit * table.velocity_unit * 2 * math.pi / 60
    return math.floor(rad_s * 1000) / 1000


def _assign(found: Sequence[FoundServo], movable: list[str] | None,
            named: dict[str, int]) -> list[tuple[str, FoundServo]]:
    """(joint name, servo) pairs: ``named`` first, the rest of the servos (by ID) to the rest of
    the joints in order (``movable``: the URDF's; ``None``: joint1, joint2, ...)."""
    from robopose.errors import ConfigError

    by_id = {s.id: s for s in found}
    for name, servo_id in named.items():
        if servo_id not in by_id:
            raise ConfigError(f"--joint {name}={servo_id}: no servo {servo_id} on the bus; found "
                              f"{', '.join(map(str, sorted(by_id)))}")
        if movable is not None and name not in movable:
            raise ConfigError(f"--joint {name}={servo_id}: the URDF has no movable joint {name!r}; "
                              f"its joints: {', '.join(movable)}")
    rest_servos = [s for s in sorted(found, key=lambda s: s.id) if s.id not in named.values()]
    if movable is None:
        taken = set(named)
        names = (f"joint{k}" for k in range(1, 10_000) if f"joint{k}" not in taken)
        rest_joints = [next(names) for _ in rest_servos]
    else:
        rest_joints = [j for j in movable if j not in named]
        if len(rest_servos) > len(rest_joints):
            extra = ", ".join(str(s.id) for s in rest_servos[len(rest_joints):])
            raise ConfigError(f"{len(found)} servos on the bus but the URDF has {len(movable)} movable "
                              f"joints; no joint left for servo(s) {extra} (name them with --joint)")
    pairs = [(name, by_id[servo_id]) for name, servo_id in named.items()]
    pairs += list(zip(rest_joints, rest_servos))
    return pairs


def _servo_lines(joint: str, servo: FoundServo, model: ServoModel, table: RegisterTable,
                 with_urdf: bool) -> list[str]:
    lines = [f"  {_flow(joint)}:",
             f"    id: {servo.id}",
             f"    model: {model.name}",
             "    direction: 1          # placeholder: run robopose calibrate",
             "    offset: 0.0           # placeholder [rad]: run robopose calibrate"]
    span = _range(servo, model)
    whole_turn = (servo.min_limit, servo.max_limit) == (model.min_tick, model.max_tick)
    if with_urdf and span is not None and not whole_turn:  # the whole turn narrows nothing
        lines.append(f"    limits: [{span[0]}, {span[1]}]   # from its Min/Max Position Limit "
                     f"({servo.min_limit}..{servo.max_limit} ticks)")
    velocity = _velocity(servo, table)
    if velocity is not None:
        lines.append(f"    max_velocity: {velocity}   # [rad/s] from its Velocity Limit "
                     f"({servo.velocity_limit})")
    registers = servo.registers.as_recorded() if servo.registers is not None else None
    if registers is not None and not registers.is_default:
        mode = "" if registers.operating_mode is None else f", operating_mode: {registers.operating_mode}"
        lines.append(f"    registers: {{homing_offset: {registers.homing_offset}, reverse: "
                     f"{'true' if registers.reverse else 'false'}{mode}}}   # as found in the servo")
    return lines


def config_text(found: Sequence[FoundServo], port: str, out: Path, urdf: Path | None, named: dict[str, int],
                name: str | None) -> str:
    """The starting config for the servos ``found`` on ``port``."""
    from robopose.drivers.registers import register_table
    from robopose.model.servo_models import MODELS_BY_NUMBER

    movable = None
    urdf_name = None
    if urdf is not None:
        from robopose.config import load_arm

        urdf_arm = load_arm(urdf)
        urdf_name = urdf_arm.name
        movable = [j.name for j in urdf_arm.tree.joints
                   if j.movable and getattr(j, "mimic", None) is None]
    pairs = _assign(found, movable, named)
    first = found[0]
    lines = [f"# Started by: robopose init --port {port}",
             f"# Next: robopose calibrate {out} --port {port}  (offsets, limits, directions)",
             "version: 1",
             f"name: {_flow(name or urdf_name or out.stem)}"]
    if urdf is not None:
        lines.append(f"urdf: {_flow(os.path.relpath(urdf.resolve(), out.resolve().parent))}")
    else:
        lines += ["# The kinematics below are placeholders: set each joint's parent, axis [in its own",
                  "# frame], xyz [m, from the parent's frame] and limits [rad] to your arm's.",
                  "joints:"]
        parent = None
        for joint, servo in pairs:
            model = MODELS_BY_NUMBER[servo.model_number]
            span = _range(servo, model) or _inward(-math.pi, math.pi)
            entry = f"  - {{name: {_flow(joint)}, "
            entry += "" if parent is None else f"parent: {_flow(parent)}, "
            axis = "[0, 0, 1]" if parent is None else "[0, 1, 0]"
            xyz = "[0, 0, 0]" if parent is None else f"[0, 0, {PLACEHOLDER_LINK}]"
            entry += f"axis: {axis}, xyz: {xyz}, limits: [{span[0]}, {span[1]}]}}"
            lines.append(entry)
            parent = joint
        lines += ["effectors:   # placeholder: the tool point in the last joint's frame [m]",
                  f"  - {{name: tip, joint: {_flow(parent)}, point: [0, 0, {PLACEHOLDER_LINK}]}}"]
    lines.append("servos:")
    for joint, servo in pairs:
        model = MODELS_BY_NUMBER[servo.model_number]
        lines += _servo_lines(joint, servo, model, register_table(model), urdf is not None)
    lines += ["bus:",
              f"  port: {_flow(port)}",
              f"  baudrate: {first.baudrate}",
              f"  protocol: {first.protocol}"]
    return "\n".join(lines) + "\n"


def _named(pairs: Sequence[str]) -> dict[str, int]:
    from robopose.errors import ConfigError

    named: dict[str, int] = {}
    for text in pairs:
        name, sep, value = text.partition("=")
        try:
            servo_id = int(value)
        except ValueError:
            servo_id = -1
        if not sep or not name or not 0 <= servo_id <= 252:
            raise ConfigError(f"--joint {text!r}: expected NAME=ID with ID in 0..252")
        if name in named or servo_id in named.values():
            raise ConfigError(f"--joint {text!r}: that joint or ID is named twice")
        named[name] = servo_id
    return named


def run(args: argparse.Namespace) -> int:
    import sys

    from robopose.cli.scan import parse_ids
    from robopose.config.arm_file import parse_arm
    from robopose.config.atomic import write_text_atomic
    from robopose.config.source import Document
    from robopose.drivers.bus import SDK_BAUD_RATES
    from robopose.drivers.scan import scan_iter
    from robopose.errors import BusError, ConfigError
    from robopose.model.servo_models import MODELS_BY_NUMBER

    out = Path(args.out)
    if (out.exists() or out.is_symlink()) and not args.force:
        raise ConfigError(f"{out}: already exists; pass --force to overwrite it")
    unknown = [b for b in args.baud if b not in SDK_BAUD_RATES]
    if unknown:
        raise ConfigError(f"--baud {unknown[0]}: not a rate dynamixel-sdk can set; choose one of "
                          f"{', '.join(map(str, SDK_BAUD_RATES))}")
    named = _named(args.joint)
    try:
        found = list(scan_iter(args.port, args.baud, args.protocol, parse_ids(args.ids)))
    except BusError as exc:
        print(f"robopose init: {exc}", file=sys.stderr)
        return 1
    if not found:
        print(f"robopose init: no servo answered on {args.port}; try other --baud or --protocol",
              file=sys.stderr)
        return 1
    buses = sorted({(s.baudrate, s.protocol) for s in found})
    if len(buses) > 1:
        raise ConfigError("servos answer at " + " and ".join(f"{b} bit/s protocol {p}" for b, p in buses)
                          + "; one config holds one bus: pass one --baud and --protocol")
    strangers = [f"id {s.id} ({s.model_name})" for s in found if s.model_number not in MODELS_BY_NUMBER]
    if strangers:
        raise ConfigError(f"robopose does not know the model of {', '.join(strangers)}")
    text = config_text(found, args.port, out, Path(args.urdf) if args.urdf else None, named, args.name)
    parse_arm(Document(text, str(out)), out.parent)  # never write what cannot be read back
    write_text_atomic(out, text)
    for servo in sorted(found, key=lambda s: s.id):
        print(servo.format())
    print(f"wrote {out}: {len(found)} servo(s); next: robopose calibrate {out} --port {args.port}")
    return 0
