"""Checks on arguments given on the command line (numbers, output paths, xacro arguments), made
before any work."""

from __future__ import annotations

import argparse
import contextlib
import math
from collections.abc import Iterator
from pathlib import Path

from robopose.errors import ConfigError


def positive(unit: str):
    """An argparse type: a finite number > 0 (``unit`` names it in the error)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"expected a positive number of {unit}, got {text!r}")
        return value

    return parse


def require_folder(path: str | Path, option: str) -> Path:
    """``path`` as a Path when the folder it goes into exists.

    Files are written atomically through a temporary file beside them, so without this check a
    missing folder would be reported under the temporary file's name, not the one given."""
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise ConfigError(f"{option} {str(path)!r}: no such directory {str(folder)!r}")
    return path


def xacro_argument(text: str) -> tuple[str, str]:
    """An argparse type: ``NAME:=VALUE`` (as ``xacro`` and ``ros2 launch`` take them)."""
    name, sep, value = text.partition(":=")
    if not sep or not name.isidentifier():
        raise argparse.ArgumentTypeError(f"expected NAME:=VALUE, got {text!r}")
    return name, value


def add_xacro_option(parser: argparse.ArgumentParser) -> None:
    """``--xacro-arg NAME:=VALUE`` (repeatable) on a command that takes an arm config."""
    if any(action.dest == "config" for action in parser._actions):
        parser.add_argument(
            "--xacro-arg", action="append", default=[], type=xacro_argument,
            metavar="NAME:=VALUE", dest="xacro_args",
            help="argument of a .xacro description (over the config's xacro_args:); repeatable",
        )


@contextlib.contextmanager
def xacro_arguments(args: argparse.Namespace) -> Iterator[None]:
    """The command's ``--xacro-arg`` values in force for every arm it loads."""
    pairs = tuple(getattr(args, "xacro_args", None) or ())
    if not pairs:
        yield
        return
    from robopose.config.xacro_expand import command_line_arguments

    with command_line_arguments(pairs):
        yield
