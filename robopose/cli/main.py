"""Entry point of the ``robopose`` command.

Each subcommand lives in its own module under :mod:`robopose.cli` with two functions:
``register(subparsers)`` adds its parser (cheap: no heavy imports at module level) and
``run(args) -> int`` does the work, importing what it needs inside. So ``robopose play``
never imports pygame and ``robopose --help`` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from robopose.cli import paths
from robopose.errors import RoboposeError, WrongFileKind

# Order is the order shown in ``robopose --help``.
COMMANDS = ("check", "ik", "export", "render", "edit", "sim", "play", "move", "capture", "record",
            "scan", "init", "calibrate", "collisions")

EXIT_OK = 0
EXIT_FAILED = 1  # the command ran and found a problem (a limit exceeded, a fault)
EXIT_BAD_INPUT = 2  # a bad file or argument, reported without a traceback
EXIT_INTERRUPTED = 130
_PATH_ERRORS = (FileNotFoundError, PermissionError, IsADirectoryError, NotADirectoryError, FileExistsError)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="robopose",
        description="Pose, animate and drive servo robot arms (Dynamixel), with a simulated bus.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        module = importlib.import_module(f"robopose.cli.{name}")
        command = module.register(sub)
        paths.add_xacro_option(command)
        command.set_defaults(_run=module.run, _parser=command)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:  # reported by the subcommand, with its usage, rather than by the top parser
        args._parser.error(f"unrecognized arguments: {' '.join(extra)}")
    try:
        with paths.xacro_arguments(args):
            code = int(args._run(args) or EXIT_OK)
        sys.stdout.flush()  # a closed pipe shows here, inside the handlers below, not at exit
        return code
    except WrongFileKind as exc:  # an animation for a config or the reverse: say how to call it
        from robopose.cli.file_kinds import message

        print(f"robopose {args.command}: {message(args.command, args, exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RoboposeError as exc:
        print(f"robopose {args.command}: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"robopose {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`robopose check ... | head`): stop quietly, and point stdout at
        # /dev/null so the interpreter's final flush does not fail again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_FAILED
    except OSError as exc:
        # A file that could not be written or read (a missing directory, no permission): the
        # path is a bad argument. Any other OS error is a fault met while running.
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"robopose {args.command}: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT if isinstance(exc, _PATH_ERRORS) else EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
