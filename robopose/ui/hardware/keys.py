"""Keys of the hardware panel → commands. Esc (see :mod:`robopose.ui.hardware.panel`) always
stops the arm, whatever else it closes."""

from __future__ import annotations

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.effects import CaptureTarget
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.calibration_keys import HELP as CALIBRATION_HELP
from robopose.ui.hardware.calibration_keys import calibration_keys
from robopose.ui.panel import Help, Key
from robopose.ui.state import EditorState

HELP: Help = (
    ("Esc or the STOP button", "stop the arm at once (live mode and playback on the bus)"),
    ("F11, F10, Shift+F10, Ctrl+F10", "hardware panel; connect; next port; list the ports"),
    ("Ctrl+L, Ctrl+B", "live mode on/off; play the animation on the bus"),
    ("Ctrl+T, Ctrl+Shift+T", "torque of all servos on/off; of the selected joint"),
    ("Ctrl+U, Ctrl+Shift+U", "teach: release the selected joint / all; the rest hold"),
    ("Ctrl+G, Ctrl+Shift+G", "measured pose as a key frame / into the pose library"),
    ("F9, Shift+F9", "record the measured motion (teach or live) / the next tolerance"),
    CALIBRATION_HELP,
)

_PLAIN: dict[int, tuple[Command, Command]] = {
    pygame.K_F10: (hs.ToggleConnect(), hs.SelectPort(1)),
    pygame.K_F11: (c.ToggleSidePage(), c.ToggleSidePage()),
    pygame.K_F9: (hs.ToggleRecord(), hs.CycleRecordTolerance()),
}
_CTRL: dict[int, tuple[Command, Command | None]] = {
    pygame.K_l: (hs.ToggleLive(), None),
    pygame.K_b: (hs.PlayOnBus(), None),
    pygame.K_u: (c.TeachSelected(), c.TeachSelected(every=True)),
    pygame.K_g: (hs.Capture(CaptureTarget.KEY), hs.Capture(CaptureTarget.LIBRARY)),
    pygame.K_F10: (hs.RefreshPorts(), None),
}


def stop_keys(key: Key, state: EditorState) -> list[Command] | None:
    """Esc: stop the arm, and close the question (as 'no'), entry, drag or help."""
    if key.key != pygame.K_ESCAPE:
        return None
    return [hs.Stop(), c.Answer(False) if state.question is not None else c.Cancel()]


def hardware_keys(key: Key, state: EditorState) -> list[Command] | None:
    """The hardware panel's commands for ``key``, or None when it is not one of its keys (or
    a question or an entry is open)."""
    if state.question is not None or state.entry is not None:
        return None
    calibrating = calibration_keys(key, state.hardware.calibration)
    if calibrating is not None:
        return calibrating
    if key.ctrl:
        if key.key == pygame.K_t:
            if key.shift:
                return [c.TorqueSelected()]
            servos = state.hardware.servos
            on = not (servos and all(r.torque for r in servos))  # off only when all are on
            return [hs.SetTorque(on)]
        plain, shifted = _CTRL.get(key.key, (None, None))
        command = shifted if key.shift else plain
        return [command] if command is not None else None
    if key.alt or key.key not in _PLAIN:
        return None
    plain_command, shifted_command = _PLAIN[key.key]
    return [shifted_command if key.shift else plain_command]
