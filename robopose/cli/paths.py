"""Checks on arguments given on the command line (numbers, output paths), made before any work."""

from __future__ import annotations

import argparse
import math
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
