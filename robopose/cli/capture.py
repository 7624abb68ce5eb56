"""``robopose capture CONFIG``: teach mode — release joints, move them by hand, capture poses.

Each Enter captures the measured pose (and saves it with ``--save``); ``q`` quits. Piped input
works the same, one capture per line, until ``q`` or its end. With ``--once`` one pose is
captured at once, without reading input.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from robopose.cli.paths import require_folder
from robopose.cli.play import EXIT_FAULT, add_bus_options, open_session


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "capture",
        help="teach mode: release joints, move them by hand, capture poses",
        description="Release torque on some joints (--joints, default all), let them be moved by "
                    "hand, and read the arm back as a pose on every Enter, or every line of piped "
                    "input ('q' or the end of input quits). --save adds the poses to a poses file "
                    "or to an animation file's pose library.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    add_bus_options(parser)
    parser.add_argument("--joints", help="comma-separated joints to release (default: all)")
    parser.add_argument("--save", metavar="FILE", help="poses file or animation file to add poses to")
    parser.add_argument("--name", default="captured", help="pose name (numbered after the first)")
    parser.add_argument("--once", action="store_true", help="capture one pose and quit")
    return parser


def save_pose(path: Path, name: str, pose, arm) -> str:
    """Add ``pose`` to ``path`` under ``name`` (numbered if taken); returns the name used.

    An animation file (one with key frames) gets it in its pose library; any other file is a
    plain ``poses:`` mapping, created when missing."""
    import yaml

    from robopose.config.animation_file import load_animation
    from robopose.config.animation_save import save_animation
    from robopose.config.atomic import write_text_atomic
    from robopose.config.bounded_yaml import load_yaml
    from robopose.config.files import read_text
    from robopose.errors import ConfigError

    data: dict[str, object] = {}
    if path.exists():
        data = load_yaml(read_text(path), str(path)) or {}
        if not isinstance(data, dict):
            raise ConfigError("expected a mapping with a 'poses' section", file=str(path))
    if "keyframes" in data:
        animation = load_animation(path, arm)
        taken = set(animation.library)
        chosen = _free(name, taken)
        library = animation.library.with_pose(chosen, pose)
        save_animation(animation.with_timeline(animation.timeline.with_library(library)), path)
        return chosen
    poses = data.setdefault("poses", {}) or {}
    if not isinstance(poses, dict):
        raise ConfigError("'poses' must be a mapping of names to poses", file=str(path), key="poses")
    chosen = _free(name, set(poses))
    poses[chosen] = {n: round(float(v), 6) for n, v in pose.as_dict().items()}
    data["poses"] = poses
    if path.exists():  # the user's file: only the new pose is written into it
        from robopose.config.config_edits import update_config_file

        update_config_file(path, lambda _: data)
    else:
        write_text_atomic(path, yaml.safe_dump(data, sort_keys=False, default_flow_style=None))
    return chosen


def _free(name: str, taken: set[str]) -> str:
    if name not in taken:
        return name
    k = 2
    while f"{name}_{k}" in taken:
        k += 1
    return f"{name}_{k}"


def _format(pose, arm) -> str:
    return ", ".join(f"{n}={pose[n]:+.4f}" for n in arm.tree.names)


def run(args: argparse.Namespace) -> int:
    from robopose.config import load_arm
    from robopose.drivers import EndAction, capture_pose, release
    from robopose.errors import BusError, PortLost

    if args.save:
        require_folder(args.save, "--save")
    arm = load_arm(args.config)
    joints = [j.strip() for j in args.joints.split(",") if j.strip()] if args.joints else None
    interactive = not args.once and sys.stdin.isatty()
    piped = not args.once and not interactive
    captured = 0
    try:
        with open_session(arm, args) as session:
            link = session.link
            released = release(link, joints)
            print(f"released {', '.join(released)} on {session.where}; move them by hand")
            try:
                while True:
                    if interactive:
                        answer = input("Enter: capture, q: quit > ")
                    elif piped:
                        answer = sys.stdin.readline()
                        if not answer:  # the end of the input
                            break
                    if not args.once and answer.strip().lower() == "q":
                        break
                    pose = capture_pose(link)
                    captured += 1
                    print(_format(pose, arm))
                    if args.save:
                        used = save_pose(Path(args.save), args.name, pose, arm)
                        print(f"saved as {used!r} in {args.save}")
                    if args.once:
                        break
            except (KeyboardInterrupt, EOFError):
                print()
            finally:
                # Goal := Present first: holds where it was left. Not on a lost port: nothing
                # more may be sent to it.
                if EndAction(args.end) is EndAction.HOLD and link.lost is None:
                    link.torque_on(released)
    except PortLost as exc:
        print(f"robopose capture: {exc}; {captured} pose(s) captured before", file=sys.stderr)
        return EXIT_FAULT
    except BusError as exc:
        print(f"robopose capture: {exc}", file=sys.stderr)
        return EXIT_FAULT
    return 0
