"""The runner's file work for a calibration: the measured values written into the arm's config
as targeted edits (:func:`robopose.config.config_edits.set_config_values`, as ``robopose
calibrate`` writes them: comments, order and every other number kept, the result checked to
load before the atomic write), then the arm loaded again from the file.

An arm with no file of its own gets the same values set in its config data as the editor
would save it, so the editor's arm carries the calibration to the next save.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import yaml

from robopose.config import dump_arm, load_arm, parse_arm
from robopose.config.bounded_yaml import load_yaml
from robopose.config.config_edits import set_config_values
from robopose.config.roundtrip import set_values
from robopose.config.source import Document
from robopose.errors import RoboposeError
from robopose.model import Arm
from robopose.ui import effects as fx
from robopose.ui.hardware.calibration_state import CalibrationNotWritten, CalibrationWritten


def calibrated_arm(path: Path | None, arm: Arm, values: dict) -> Arm:
    """``values`` (key path → value) written into ``path`` and the arm loaded from it; with no
    path, ``arm`` with them (its source kept)."""
    if path is not None:
        set_config_values(path, values)
        return load_arm(path)
    name = f"<{arm.name} in the editor>"
    data = set_values(load_yaml(dump_arm(arm), name), values)
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    base = arm.source.parent if arm.source is not None else None
    return replace(parse_arm(Document(text, name), base), source=arm.source)


def write_calibration(effect: fx.WriteCalibration) -> CalibrationWritten | CalibrationNotWritten:
    """Carry out ``effect``; the outcome as the command that reports it (a config the values
    cannot go into, e.g. a named pose outside the measured limits, is left as it was)."""
    values = {key: value for key, value in effect.result.values}
    try:
        arm = calibrated_arm(effect.path, effect.arm, values)
    except (RoboposeError, OSError) as exc:
        where = effect.path if effect.path is not None else "the arm"
        return CalibrationNotWritten(f"{effect.result.what} not written, {where} unchanged: "
                                     f"{exc}", effect.result)
    return CalibrationWritten(arm, effect.result, effect.path)
