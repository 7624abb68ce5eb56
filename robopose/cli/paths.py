"""Checks on output paths given on the command line, made before any work is done."""

from __future__ import annotations

from pathlib import Path

from robopose.errors import ConfigError


def require_folder(path: str | Path, option: str) -> Path:
    """``path`` as a Path when the folder it goes into exists.

    Files are written atomically through a temporary file beside them, so without this check a
    missing folder would be reported under the temporary file's name, not the one given."""
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise ConfigError(f"{option} {str(path)!r}: no such directory {str(folder)!r}")
    return path
