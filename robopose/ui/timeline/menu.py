"""The dope sheet's, curves view's and transport's user-facing actions for menus and toolbars:
(label, key text, command factory). The keys are those :mod:`robopose.ui.timeline.dope_keys`
maps; a factory takes no arguments and returns the command to apply."""

from __future__ import annotations

from collections.abc import Callable

from robopose.motion import Interpolation
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline import dope_commands as dk

MenuEntry = tuple[str, str, Callable[[], object]]

TIMELINE_MENU: tuple[MenuEntry, ...] = (
    ("Dope sheet", "J", dk.ToggleSheet),
    ("Curves view", "Y", dk.ToggleCurves),
    ("Velocity and acceleration", "Shift+Y", dk.ToggleDerivatives),
    ("Show the whole animation", "F (dope sheet)", dk.FrameAll),
    ("Select all keys", "Ctrl+A (dope sheet)", dk.SelectAllKeys),
    ("Copy keys", "Ctrl+C (dope sheet)", dk.CopyKeys),
    ("Cut keys", "Ctrl+X (dope sheet)", dk.CutKeys),
    ("Paste keys at the playhead", "Ctrl+V (dope sheet)", dk.PasteKeys),
    ("Duplicate keys", "Shift+D (dope sheet)", dk.DuplicateKeys),
    ("Delete keys", "Delete, X (dope sheet)", dk.DeleteKeys),
    ("Interpolation: smooth", "T cycles", lambda: tc.SetInterpolation(Interpolation.SMOOTH)),
    ("Interpolation: ease", "T cycles", lambda: tc.SetInterpolation(Interpolation.EASE)),
    ("Interpolation: linear", "T cycles", lambda: tc.SetInterpolation(Interpolation.LINEAR)),
    ("Interpolation: step", "T cycles", lambda: tc.SetInterpolation(Interpolation.STEP)),
    ("Straight line (next effector, or joint by joint)", "Shift+T", tc.CycleLine),
    ("Straight line's turn (free, direction, pitch, frame)", "Alt+T", tc.CycleTurn),
    ("Tangent mode (auto-clamped, aligned, free, vector)", "V", dk.CycleTangent),
    ("Add marker at the playhead", "Ctrl+M", dk.AddMarker),
    ("Delete the nearest marker", "Ctrl+Shift+M", dk.DeleteMarker),
    ("Previous frame", "Alt+Left", lambda: dk.StepFrame(-1)),
    ("Next frame", "Alt+Right", lambda: dk.StepFrame(1)),
    ("Play range in point", "Alt+I", lambda: dk.SetRangePoint(loop=False, out=False)),
    ("Play range out point", "Alt+O", lambda: dk.SetRangePoint(loop=False, out=True)),
    ("Loop range in point", "Alt+Shift+I", lambda: dk.SetRangePoint(loop=True, out=False)),
    ("Loop range out point", "Alt+Shift+O", lambda: dk.SetRangePoint(loop=True, out=True)),
    ("Clear play and loop ranges", "Alt+X", dk.ClearRanges),
    ("Slower playback", "[", lambda: tc.ChangeSpeed(-1)),
    ("Faster playback", "]", lambda: tc.ChangeSpeed(1)),
)
