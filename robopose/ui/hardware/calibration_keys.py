"""Keys of the panel's calibration → commands: Ctrl+K calibrate, Ctrl+Shift+K adopt the
servos' calibration, Ctrl+Alt+K clear it (asks); during the steps Enter is Next, digits and
Backspace type the margin [°]. Esc (the stop key) cancels at any step."""

from __future__ import annotations

import pygame

from robopose.ui.commands import Command
from robopose.ui.hardware import calibration_state as cs
from robopose.ui.hardware.calibration_state import CalibrationPanel
from robopose.ui.panel import Key

HELP = ("Ctrl+K, Ctrl+Shift+K, Ctrl+Alt+K",
        "calibrate (Enter: next step, digits: margin °); adopt / clear the servos' calibration")
_ENTER = (pygame.K_RETURN, pygame.K_KP_ENTER)
_CHARS = {**{getattr(pygame, f"K_{d}"): str(d) for d in range(10)},
          **{getattr(pygame, f"K_KP{d}"): str(d) for d in range(10)},
          pygame.K_PERIOD: ".", pygame.K_KP_PERIOD: "."}


def calibration_keys(key: Key, panel: CalibrationPanel) -> list[Command] | None:
    """The calibration's commands for ``key``, or None when it is not one of its keys."""
    if key.ctrl and key.key == pygame.K_k:
        if panel.active:
            return []
        if key.alt:
            return [cs.ClearServoCalibration()]
        return [cs.AdoptServoCalibration() if key.shift else cs.StartCalibration()]
    if not panel.active or key.ctrl or key.alt:
        return None
    if key.key in _ENTER:
        return [cs.CalibrationNext()]
    if key.key == pygame.K_BACKSPACE:
        return [cs.SetCalibrationMargin(panel.margin_text[:-1])]
    if key.key in _CHARS:
        return [cs.SetCalibrationMargin(panel.margin_text + _CHARS[key.key])]
    return None
