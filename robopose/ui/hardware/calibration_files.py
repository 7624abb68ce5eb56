"""The runner's file work for a calibration: the measured values written into the arm's config
as targeted edits (:func:`robopose.config.config_edits.set_config_values`, as ``robopose
calibrate`` writes them: comments, order and every other number kept, the result checked to
load before the atomic write), then the arm loaded again from the file.

An arm with no file of its own gets the same edits on its config text as the editor would save
it, in a scratch file, so the editor's arm carries the calibration to the next save.
"""

from __future__ import annotations

import tempfile
from dataclasses import replace
from pathlib import Path

from robopose.config import dump_arm, load_arm
from robopose.config.config_edits import set_config_values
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
    with tempfile.TemporaryDirectory(prefix="robopose-calibration-") as folder:
        scratch = Path(folder) / f"{arm.name or 'arm'}.yaml"
        scratch.write_text(dump_arm(arm), encoding="utf-8")
        set_config_values(scratch, values)
        return replace(load_arm(scratch), source=arm.source)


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
