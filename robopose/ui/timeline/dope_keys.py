"""Keys of the dope sheet, the curves view and the transport → commands.

Ctrl+C, Ctrl+X, Ctrl+V, Ctrl+A, Shift+D, Delete, X and F act on keys only while the dope sheet
has the focus (it was clicked last); otherwise they stay the editor's (Ctrl+C / Ctrl+V copy and
paste the pose)."""

from __future__ import annotations

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.panel import Help, Key
from robopose.ui.state import EditorState, EntryPurpose
from robopose.ui.timeline import dope_commands as dk

HELP: Help = (
    ("J, Y, Shift+Y", "dope sheet on/off; curves view on/off; velocity and acceleration vs caps"),
    ("click, Shift+click, drag on empty rows",
     "dope sheet: select keys, add/toggle, box select"),
    ("drag selected keys", "move them (snap to 1/30 s frames and other keys; Alt: no snap)"),
    ("Ctrl+C, Ctrl+X, Ctrl+V, Shift+D",
     "dope sheet focused: copy, cut, paste keys at the playhead, duplicate (else: the pose)"),
    ("Delete or X, Ctrl+A, F", "dope sheet focused: delete keys, select all, whole animation"),
    ("wheel, Ctrl+wheel, middle drag", "dope sheet: zoom the time axis, pan it, pan it"),
    ("click a name's triangle", "fold / unfold a branch of the joint tree"),
    ("drag a key in the curves view", "change its value (up/down) and time (left/right)"),
    ("drag a handle, V", "curves view: set a selected key's slope; tangent mode of the selection"),
    ("Ctrl+M, F8, Ctrl+Shift+M", "marker at the playhead; rename / delete the nearest"),
    ("Alt+Left, Alt+Right", "one frame (1/30 s) back / forward"),
    ("Alt+I, Alt+O, Alt+Shift+I/O, Alt+X",
     "play range in / out; loop range in / out; clear both"),
)

_ALWAYS: dict[tuple[int, bool], Command] = {
    (pygame.K_j, False): dk.ToggleSheet(),
    (pygame.K_y, False): dk.ToggleCurves(),
    (pygame.K_y, True): dk.ToggleDerivatives(),
    (pygame.K_F8, False): c.BeginEntry(EntryPurpose.MARKER_NAME),
    (pygame.K_v, False): dk.CycleTangent(),
}
_ALT: dict[tuple[int, bool], Command] = {
    (pygame.K_LEFT, False): dk.StepFrame(-1),
    (pygame.K_RIGHT, False): dk.StepFrame(1),
    (pygame.K_i, False): dk.SetRangePoint(loop=False, out=False),
    (pygame.K_o, False): dk.SetRangePoint(loop=False, out=True),
    (pygame.K_i, True): dk.SetRangePoint(loop=True, out=False),
    (pygame.K_o, True): dk.SetRangePoint(loop=True, out=True),
    (pygame.K_x, False): dk.ClearRanges(),
}
_CTRL: dict[tuple[int, bool], Command] = {
    (pygame.K_m, False): dk.AddMarker(),
    (pygame.K_m, True): dk.DeleteMarker(),
}
_FOCUSED_CTRL: dict[int, Command] = {
    pygame.K_c: dk.CopyKeys(),
    pygame.K_x: dk.CutKeys(),
    pygame.K_v: dk.PasteKeys(),
    pygame.K_a: dk.SelectAllKeys(),
}
_FOCUSED: dict[tuple[int, bool], Command] = {
    (pygame.K_d, True): dk.DuplicateKeys(),
    (pygame.K_DELETE, False): dk.DeleteKeys(),
    (pygame.K_BACKSPACE, False): dk.DeleteKeys(),
    (pygame.K_x, False): dk.DeleteKeys(),
    (pygame.K_f, False): dk.FrameAll(),
}


def dope_keys(key: Key, state: EditorState) -> list[Command] | None:
    """The sheet's commands for ``key``, or None when it is not one of its keys."""
    focused = state.timeline.sheet.focused and state.timeline.sheet_shown
    shape = (key.key, key.shift)
    if key.alt and not key.ctrl:
        return [_ALT[shape]] if shape in _ALT else None
    if key.ctrl:
        if focused and not key.shift and key.key in _FOCUSED_CTRL:
            return [_FOCUSED_CTRL[key.key]]
        return [_CTRL[shape]] if shape in _CTRL else None
    if focused and shape in _FOCUSED:
        return [_FOCUSED[shape]]
    return [_ALWAYS[shape]] if shape in _ALWAYS else None
