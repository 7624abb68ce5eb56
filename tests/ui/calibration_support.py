"""The calibration commands' cases for the spine's every-kind test."""

from dataclasses import replace

from robopose.ui import effects as fx
from robopose.ui.hardware import calibration_state as cs
from robopose.ui.hardware.state import SidePage


def _queued(action):
    return lambda b, a: fx.Calibrate(action, a.effects[0].margin) in a.effects


def calibration_cases(s):
    """(command, what must hold after it) for every calibration command, on the connected
    OpenMANIPULATOR-X state of the spine's test (no file of its own)."""
    result = cs.CalibrationResult(((("servos", "joint1", "offset"), 0.25),),
                                  ("joint1: offset 0 -> 0.25 rad",))
    spec = replace(s.doc.arm.servos[0], offset=0.25)
    arm = replace(s.doc.arm, servos=(spec, *s.doc.arm.servos[1:]))
    return [
        (cs.StartCalibration(), lambda b, a: _queued(fx.CalibrationAction.BEGIN)(b, a)
         and a.side is SidePage.HARDWARE),  # the steps show on the hardware page
        (cs.CalibrationNext(), lambda b, a: a == b),  # no calibration going
        (cs.CancelCalibration(), lambda b, a: a == b),
        (cs.SetCalibrationMargin("3.5"), lambda b, a: a.hardware.calibration.margin_text == "3.5"),
        (cs.AdoptServoCalibration(), _queued(fx.CalibrationAction.ADOPT)),
        (cs.ClearServoCalibration(), lambda b, a: a.hardware.calibration.step
         is cs.CalStep.CONFIRM_CLEAR and a.effects == ()),
        (cs.CalibrationMeasured(result), lambda b, a: a.effects
         == (fx.WriteCalibration(None, b.doc.arm, result),)),
        (cs.CalibrationWritten(arm, result, None), lambda b, a: a.doc.arm == arm and a.dirty
         and len(a.history.undo) == len(b.history.undo) + 1 and fx.Connect("sim://") in a.effects
         and "joint1: offset 0 -> 0.25 rad" in a.message),
        (cs.CalibrationNotWritten("calibration not written: no room", result),
         lambda b, a: "no room" in a.message and "servos.joint1.offset: 0.25"
         in a.hardware.calibration.report),
    ]
