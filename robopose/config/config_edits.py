"""Targeted edits of a config file the user wrote, e.g. calibration writing
``servos.<joint>.offset``: only what is set changes, comments, order, style and untouched
numbers stay as written (:mod:`robopose.config.roundtrip`), and an arm config must still load
as one before anything is written.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from robopose.config.arm_file import parse_arm
from robopose.config.bounded_yaml import load_yaml
from robopose.config.roundtrip import DELETE, MISSING, KeyPath, Missing, set_values, update_yaml_file
from robopose.config.source import Document

__all__ = ["DELETE", "check_arm_text", "set_config_values", "update_config_file"]

Check = Callable[[str, str], object]


def check_arm_text(text: str, file: str) -> None:
    """Raise (located) unless ``text`` loads as an arm config; other YAML only has to parse."""
    data = load_yaml(text, file)
    if isinstance(data, dict) and ("joints" in data or "urdf" in data):
        parse_arm(Document(text, file), Path(file).parent)


def update_config_file(path: str | Path, edit: Callable[[Any], Any],
                       check: Check | Missing | None = MISSING) -> str:
    """Apply ``edit`` to the plain data of the YAML file ``path`` and write the result back as
    the smallest edit of the file's text (comments, order, style and untouched numbers kept).

    ``edit`` receives a deep copy of the data (mappings, lists, scalars) and either changes it
    in place and returns None, or returns the new data. ``check(text, file)`` is run on the
    new text before anything is written and may raise (default: an arm config must still load
    as one, :func:`check_arm_text`; pass None to skip). The write is atomic. Returns the new
    text.

    Raises :class:`~robopose.errors.ConfigError` (located) when the file cannot be read or does
    not parse, or when the check refuses the result; the file is then left untouched.
    """
    return update_yaml_file(path, edit, check_arm_text if isinstance(check, Missing) else check)


def set_config_values(path: str | Path, values: Mapping[str | KeyPath, Any],
                      check: Check | Missing | None = MISSING) -> str:
    """Set values in the YAML file ``path`` by key path, keeping everything else as written.

    Keys are dotted strings (``"servos.joint1.offset"``) or tuples (``("joints", 0,
    "limits")``, for list indices or keys holding dots). Missing mappings on the way are made;
    :data:`DELETE` as a value removes the key. Otherwise as :func:`update_config_file`
    (checked, atomic, refused with a located error on a broken file). Returns the new text.

    >>> set_config_values("arm.yaml", {"servos.joint1.offset": 0.0123,
    ...                                "servos.joint1.direction": -1})  # doctest: +SKIP
    """
    return update_config_file(path, lambda data: set_values(data, values), check)
