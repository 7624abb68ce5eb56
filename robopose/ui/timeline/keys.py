"""Keys of the timeline panel → commands."""

from __future__ import annotations

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.panel import Help, Key
from robopose.ui.state import EditorState, EntryPurpose
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline import files as tf

HELP: Help = (
    ("I, Shift+I, U", "key frame at the playhead: pose on screen, library pose, interpolated"),
    ("drag a key / the ruler", "retime the key (Shift: no 0.05 s snap) / scrub the playhead"),
    (", .  D", "previous / next key frame; delete the selected key frame"),
    ("T, F7", "cycle the selected segment's interpolation; type the key's hold [s]"),
    ("Shift+T", "the selected segment: joint by joint, or a straight line of each effector"),
    ("Alt+T", "the selected straight line's turn: as the effector says, free, direction, pitch, frame"),
    ("G, Shift+G, Home, End", "play / pause, loop on/off, playhead to the start / end"),
    ("[ ]  O", "playback slower / faster; onion skin on/off"),
    ("Ctrl+R", "retime the segments the pre-flight check marks"),
    ("Ctrl+O, Ctrl+Shift+O", "open an animation (typed path); open the last recent one"),
    ("Ctrl+E, Ctrl+Shift+E, Ctrl+Shift+N", "save the animation, save as, new animation"),
    ("Ctrl+Shift+R", "render the animation to PNG frames (typed folder)"),
)

_PLAIN: dict[int, tuple[Command, Command | None]] = {
    pygame.K_i: (c.KeyFromPose(), c.KeyFromLibrary()),
    pygame.K_u: (tc.KeyFromInterpolated(), None),
    pygame.K_d: (tc.DeleteKey(), None),
    pygame.K_t: (tc.SetInterpolation(), tc.CycleLine()),
    pygame.K_COMMA: (tc.SelectKey(-1), None),
    pygame.K_PERIOD: (tc.SelectKey(1), None),
    pygame.K_g: (tc.TogglePlay(), tc.ToggleLoop()),
    pygame.K_LEFTBRACKET: (tc.ChangeSpeed(-1), None),
    pygame.K_RIGHTBRACKET: (tc.ChangeSpeed(1), None),
    pygame.K_o: (tc.ToggleOnion(), None),
    pygame.K_F7: (c.BeginEntry(EntryPurpose.KEY_HOLD), None),
}
_CTRL: dict[int, tuple[Command | None, Command | None]] = {
    pygame.K_r: (tc.Retime(), c.BeginEntry(EntryPurpose.RENDER_FOLDER)),
    pygame.K_o: (c.BeginEntry(EntryPurpose.ANIMATION_OPEN), None),  # shift: below
    pygame.K_e: (tf.SaveAnimation(), c.BeginEntry(EntryPurpose.ANIMATION_SAVE_AS)),
    pygame.K_n: (None, tf.NewAnimation()),  # plain Ctrl+N is the editor's
}


def timeline_keys(key: Key, state: EditorState) -> list[Command] | None:
    """The timeline's commands for ``key``, or None when it is not one of its keys."""
    ts = state.timeline
    if key.ctrl:
        if key.key == pygame.K_o and key.shift:
            index = next((k for k, p in enumerate(ts.recent) if p != ts.path), 0)
            return [tf.OpenRecent(index)]
        plain, shifted = _CTRL.get(key.key, (None, None))
        command = shifted if key.shift else plain
        return [command] if command is not None else None
    if key.alt:
        return [tc.CycleTurn()] if key.key == pygame.K_t and not key.shift else None
    if key.key in (pygame.K_HOME, pygame.K_END):
        return [tc.Scrub(0.0 if key.key == pygame.K_HOME else ts.duration)]
    if key.key in _PLAIN:
        plain_command, shifted_command = _PLAIN[key.key]
        return [shifted_command if key.shift and shifted_command is not None else plain_command]
    return None
