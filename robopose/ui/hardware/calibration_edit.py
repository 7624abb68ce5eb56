"""The calibration commands applied to the editor's state: pure, no pygame, no I/O.

The panel's steps queue :class:`~robopose.ui.effects.Calibrate` bus effects; a finished
measurement (:class:`CalibrationMeasured`) queues a :class:`~robopose.ui.effects.WriteCalibration`
into the arm's config file — the one it was loaded from, written as targeted edits — or, when
the arm has no file of its own yet (a bundled arm, a URDF), onto the arm in the editor for the
next save. The written arm comes back (:class:`CalibrationWritten`) and replaces the editor's
as one undo step, and the panel connects again, now driving the new calibration.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from robopose.ui import effects as fx
from robopose.ui.editor import posing
from robopose.ui.hardware.calibration_state import (
    AdoptServoCalibration,
    CalibrationCommand,
    CalibrationMeasured,
    CalibrationNext,
    CalibrationNotWritten,
    CalibrationPanel,
    CalibrationResult,
    CalibrationWritten,
    CalStep,
    CancelCalibration,
    ClearServoCalibration,
    SetCalibrationMargin,
    StartCalibration,
    idle,
)
from robopose.ui.hardware.state import SidePage
from robopose.ui.state import EditorState

MARGIN_CHARS = 6  # the margin entry's length


def own_file(s: EditorState) -> Path | None:
    """The config the arm was loaded from and is saved to, if it has one (a bundled arm or a
    URDF is saved as a new file, so it has none yet)."""
    return s.path if s.path is not None and s.doc.arm.source == s.path else None


def _panel(s: EditorState, panel: CalibrationPanel, message: str = "",
           *effects: fx.BusEffect) -> EditorState:
    h = s.hardware
    h = replace(h, calibration=panel, effects=(*h.effects, *effects))
    return replace(s, hardware=h, message=message or s.message)


def _refusal(s: EditorState, needs_link: bool) -> str | None:
    h = s.hardware
    if h.calibration.active:
        return "a calibration is going: finish it or cancel it (Esc)"
    if needs_link and not h.connected:
        return "calibrate: connect first (F10)"
    if h.live or h.playing:
        return "calibrate: stop live mode and the playback on the bus first"
    if own_file(s) is not None and s.dirty:
        return (f"calibrate: the arm has unsaved changes; save them first (Ctrl+S): the "
                f"calibration is written into {s.path} and the arm reloaded from it")
    return None


def _margin_problem(panel: CalibrationPanel) -> str:
    return f"the margin must be degrees in 0..45, got {panel.margin_text!r}"


def apply_calibration(s: EditorState, command: CalibrationCommand) -> EditorState:
    """The editor's state after a calibration command (its bus and file work queued)."""
    panel = s.hardware.calibration
    match command:
        case StartCalibration() | AdoptServoCalibration() | ClearServoCalibration():
            refused = _refusal(s, isinstance(command, StartCalibration))
            if refused is not None:
                return replace(s, message=refused)
            s = replace(s, side=SidePage.HARDWARE)  # the steps are shown there
            if isinstance(command, ClearServoCalibration):
                return _panel(s, replace(idle(panel), step=CalStep.CONFIRM_CLEAR),
                              "clear the servos' calibration registers? Enter: clear, Esc: keep")
            if isinstance(command, AdoptServoCalibration):
                return _panel(s, replace(idle(panel), step=CalStep.WRITING),
                              "adopting the servos' calibration ...",
                              fx.Calibrate(fx.CalibrationAction.ADOPT))
            margin = panel.margin
            if margin is None:
                return replace(s, message=_margin_problem(panel))
            return _panel(s, replace(idle(panel), report=()), "calibrate: torque off ...",
                          fx.Calibrate(fx.CalibrationAction.BEGIN, margin))
        case CalibrationNext():
            return _next(s, panel)
        case CancelCalibration():
            if panel.step is CalStep.CONFIRM_CLEAR:
                return _panel(s, idle(panel), "kept the servos' calibration registers")
            if not panel.active or panel.step is CalStep.WRITING:
                return s
            return _panel(s, idle(panel), "cancelling the calibration ...",
                          fx.Calibrate(fx.CalibrationAction.CANCEL))
        case SetCalibrationMargin(text):
            if panel.step not in (CalStep.IDLE, CalStep.ZERO, CalStep.RANGE):
                return s
            return _panel(s, replace(panel, margin_text=text[:MARGIN_CHARS]))
        case CalibrationMeasured(result):
            return _measured(s, panel, result)
        case CalibrationWritten(arm, result, path):
            doc = replace(s.doc, arm=arm, pose=s.doc.pose.clip(arm.tree))
            where = f"written into {path}" if path is not None else (
                "put on the arm in the editor (it has no file of its own yet; Ctrl+S saves "
                f"it{' to ' + str(s.path) if s.path is not None else ''})")
            changed = "; ".join(result.lines) or "nothing changed"
            out = posing.commit(s, doc, f"{result.what} {where}: {changed}")
            if path is not None:  # the file holds it now
                out = replace(out, saved=replace(out.saved, arm=arm))
            return _panel(out, replace(idle(panel), report=(
                f"{result.what} {where}:", *(result.lines or ("nothing changed",)))),
                out.message, fx.Connect(s.hardware.port))
        case CalibrationNotWritten(message, result):
            lines = tuple(f"servos.{'.'.join(map(str, key[1:]))}: {value}"
                          for key, value in result.values)
            return _panel(s, replace(idle(panel), report=(message, *lines)), message,
                          fx.Connect(s.hardware.port))
    raise TypeError(f"not a calibration command: {command!r}")


def _next(s: EditorState, panel: CalibrationPanel) -> EditorState:
    if panel.step is CalStep.CONFIRM_CLEAR:
        return _panel(s, replace(panel, step=CalStep.WRITING),
                      "clearing the servos' calibration registers ...",
                      fx.Calibrate(fx.CalibrationAction.CLEAR))
    if panel.step not in (CalStep.ZERO, CalStep.RANGE, CalStep.DIRECTION):
        return s
    margin = panel.margin
    if margin is None:
        return _panel(s, replace(panel, error=_margin_problem(panel)), _margin_problem(panel))
    return _panel(s, panel, "", fx.Calibrate(fx.CalibrationAction.NEXT, margin))


def _measured(s: EditorState, panel: CalibrationPanel, result: CalibrationResult) -> EditorState:
    """Write what was measured: into the arm's own file, else onto the arm in the editor."""
    if not result.values:
        return _panel(s, replace(idle(panel), report=(f"{result.what}: the config already "
                                                      "holds this calibration",)),
                      f"{result.what}: nothing to change", fx.Connect(s.hardware.port))
    effect = fx.WriteCalibration(own_file(s), s.doc.arm, result)
    out = _panel(s, replace(panel, step=CalStep.WRITING, result=None),
                 f"writing the {result.what} ...")
    return replace(out, effects=(*out.effects, effect))
