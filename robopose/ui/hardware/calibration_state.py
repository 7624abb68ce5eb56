"""The hardware panel's calibration as plain data: where the guided steps are, what they show,
and the commands that move them. No pygame, no I/O.

The steps are those of ``robopose calibrate`` (:class:`robopose.drivers.calibration.
CalibrationSession`): torque off, the zero pose (offsets), each joint through its whole range
(limits, pulled in by a margin the user types), each joint a little in its positive direction
(directions). The commands queue :class:`~robopose.ui.effects.Calibrate` bus effects; the
session (:mod:`robopose.ui.hardware.calibration_session`) does the bus work and leaves the
outcome in :attr:`CalibrationPanel.result`, which the editor writes into the arm's config
(:mod:`robopose.ui.hardware.calibration_edit`). A stop (Esc) cancels the steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import get_args

from robopose.model import Arm

DEFAULT_MARGIN = "2"  # [°] of servo rotation, as the terminal's --margin
MAX_MARGIN = 45.0  # [°]

KeyPath = tuple[str | int, ...]


class CalStep(Enum):
    """Where the panel's calibration is."""

    IDLE = "idle"
    ZERO = "Step 1 of 3: put the arm in its zero pose, then Next (Enter)."
    RANGE = "Step 2 of 3: move each joint through its whole range, then Next (Enter)."
    DIRECTION = "Step 3 of 3: move each joint a little in its positive direction, then Next (Enter):"
    CONFIRM_CLEAR = ("Clear servo calibration: write Homing Offset 0 and clear the Drive Mode "
                     "reverse bit in every servo (EEPROM), moving their effect into the config? "
                     "Enter: clear, Esc: keep them.")
    WRITING = "writing the calibration ..."


@dataclass(frozen=True)
class Span:
    """One joint's servo during the range step: the extremes reached so far and where it is
    now [rad of servo rotation, from the zero pose]."""

    joint: str
    low: float
    high: float
    now: float


@dataclass(frozen=True)
class CalibrationResult:
    """What a calibration measured, to be written: config key paths and values, and the lines
    that say what changed."""

    values: tuple[tuple[KeyPath, object], ...]
    lines: tuple[str, ...]
    what: str = "calibration"  # or "adopted servo calibration", "cleared servo calibration"


@dataclass(frozen=True)
class CalibrationPanel:
    """The calibration part of the hardware panel: the step, the margin as typed [°], the
    servo count and arm name the intro names, the live ranges (step 2), each joint's positive
    sense in words (step 3), the last step's error, the finished bus work to write, and what
    the last calibration changed."""

    step: CalStep = CalStep.IDLE
    margin_text: str = DEFAULT_MARGIN
    servos: int = 0
    arm: str = ""
    spans: tuple[Span, ...] = ()
    senses: tuple[tuple[str, str], ...] = ()
    error: str = ""
    result: CalibrationResult | None = None
    report: tuple[str, ...] = ()

    @property
    def active(self) -> bool:
        return self.step is not CalStep.IDLE

    @property
    def margin(self) -> float | None:
        """The typed margin [rad], or None when it is not a number in 0..45°."""
        try:
            degrees = float(self.margin_text)
        except ValueError:
            return None
        return math.radians(degrees) if 0.0 <= degrees <= MAX_MARGIN else None


# -- commands --------------------------------------------------------------------------------


@dataclass(frozen=True)
class StartCalibration:
    """Begin the guided steps (connected, not live or playing): torque off, step 1."""


@dataclass(frozen=True)
class CalibrationNext:
    """The step is done (Enter): capture it and go on."""


@dataclass(frozen=True)
class CancelCalibration:
    """Abort at any step: torque back as it was, nothing written."""


@dataclass(frozen=True)
class SetCalibrationMargin:
    """The margin as typed so far [°]."""

    text: str


@dataclass(frozen=True)
class AdoptServoCalibration:
    """Take the servos' own calibration registers into the config (``calibrate --adopt``)."""


@dataclass(frozen=True)
class ClearServoCalibration:
    """Ask, then zero the servos' calibration registers and move their effect into the config
    (``calibrate --clear``)."""


@dataclass(frozen=True)
class CalibrationMeasured:
    """The session finished the bus work: ``result`` is to be written into the config."""

    result: CalibrationResult


@dataclass(frozen=True)
class CalibrationWritten:
    """The runner wrote the calibration: ``arm`` as reloaded from ``path`` (None: kept on the
    arm in the editor, there is no file to write into yet)."""

    arm: Arm
    result: CalibrationResult
    path: Path | None


@dataclass(frozen=True)
class CalibrationNotWritten:
    """The runner could not write the calibration; ``message`` says why."""

    message: str
    result: CalibrationResult


CalibrationCommand = (StartCalibration | CalibrationNext | CancelCalibration
                      | SetCalibrationMargin | AdoptServoCalibration | ClearServoCalibration
                      | CalibrationMeasured | CalibrationWritten | CalibrationNotWritten)
CALIBRATION_COMMANDS = get_args(CalibrationCommand)
# what the session and the runner report: it passes an open question or entry
CALIBRATION_OUTCOMES = (CalibrationMeasured, CalibrationWritten, CalibrationNotWritten)


def idle(panel: CalibrationPanel) -> CalibrationPanel:
    """The panel with no calibration going (the typed margin kept)."""
    return CalibrationPanel(margin_text=panel.margin_text, report=panel.report)
