"""Keys of the timeline and hardware panels → commands (the editor's input module asks here
first). Esc always stops the arm, whatever else it closes."""

from __future__ import annotations

import pygame

from robopose.ui import commands as c
from robopose.ui import spine as tp
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.state import CaptureTarget
from robopose.ui.state import EditorState, EntryPurpose
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf

# Every key of the two panels, for the help overlay.
PANEL_HELP: tuple[tuple[str, str], ...] = (
    ("Esc or the STOP button", "stop the arm at once (live mode and playback on the bus)"),
    ("I, Shift+I, U", "key frame at the playhead: pose on screen, library pose, interpolated"),
    ("drag a key / the ruler", "retime the key (Shift: no 0.05 s snap) / scrub the playhead"),
    (", .  D", "previous / next key frame; delete the selected key frame"),
    ("T, F7", "cycle the selected segment's interpolation; type the key's hold [s]"),
    ("G, Shift+G, Home, End", "play / pause, loop on/off, playhead to the start / end"),
    ("[ ]  O", "playback slower / faster; onion skin on/off"),
    ("Ctrl+R", "retime the segments the pre-flight check marks"),
    ("Ctrl+O, Ctrl+Shift+O", "open an animation (typed path); open the last recent one"),
    ("Ctrl+E, Ctrl+Shift+E, Ctrl+Shift+N", "save the animation, save as, new animation"),
    ("Ctrl+Shift+R", "render the animation to PNG frames (typed folder)"),
    ("F11, F10, Shift+F10, Ctrl+F10", "hardware panel; connect; next port; list the ports"),
    ("Ctrl+L, Ctrl+B", "live mode on/off; play the animation on the bus"),
    ("Ctrl+T, Ctrl+Shift+T", "torque of all servos on/off; of the selected joint"),
    ("Ctrl+U, Ctrl+Shift+U", "teach: release the selected joint / all; the rest hold"),
    ("Ctrl+G, Ctrl+Shift+G", "measured pose as a key frame / into the pose library"),
)

_SIMPLE = {
    pygame.K_i: (tp.KeyFromPose(), tp.KeyFromLibrary()),
    pygame.K_u: (te.KeyFromInterpolated(), None),
    pygame.K_d: (te.DeleteKey(), None),
    pygame.K_t: (te.SetInterpolation(), None),
    pygame.K_COMMA: (te.SelectKey(-1), None),
    pygame.K_PERIOD: (te.SelectKey(1), None),
    pygame.K_g: (te.TogglePlay(), te.ToggleLoop()),
    pygame.K_LEFTBRACKET: (te.ChangeSpeed(-1), None),
    pygame.K_RIGHTBRACKET: (te.ChangeSpeed(1), None),
    pygame.K_o: (te.ToggleOnion(), None),
    pygame.K_F10: (hs.ToggleConnect(), hs.SelectPort(1)),
    pygame.K_F11: (tp.ToggleSidePage(), None),
}

_CTRL = {
    pygame.K_r: (te.Retime(), c.BeginEntry(EntryPurpose.RENDER_FOLDER)),
    pygame.K_o: (c.BeginEntry(EntryPurpose.ANIMATION_OPEN), None),  # shift: see _ctrl
    pygame.K_e: (tf.SaveAnimation(), c.BeginEntry(EntryPurpose.ANIMATION_SAVE_AS)),
    pygame.K_l: (hs.ToggleLive(), None),
    pygame.K_b: (hs.PlayOnBus(), None),
    pygame.K_t: (None, tp.TorqueSelected()),  # plain: see _ctrl
    pygame.K_u: (tp.TeachSelected(), tp.TeachSelected(every=True)),
    pygame.K_g: (hs.Capture(CaptureTarget.KEY), hs.Capture(CaptureTarget.LIBRARY)),
    pygame.K_F10: (hs.RefreshPorts(), None),
}


def _ctrl(key: int, shift: bool, state: EditorState) -> list | None:
    ts = state.timeline
    if key == pygame.K_n and shift:
        return [tf.NewAnimation()]
    if key == pygame.K_o and shift:
        index = next((k for k, p in enumerate(ts.recent) if p != ts.path), 0)
        return [tf.OpenRecent(index)]
    if key == pygame.K_t and not shift:
        servos = state.hardware.servos
        on = not (servos and all(r.torque for r in servos))  # off only when all are on
        return [hs.SetTorque(on)]
    if key in _CTRL:
        plain, shifted = _CTRL[key]
        command = shifted if shift else plain
        return [command] if command is not None else None
    return None


def panel_keys(event: pygame.event.Event, state: EditorState) -> list | None:
    """The commands for a KEYDOWN ``event`` when it belongs to the panels, else ``None``."""
    key, mods = event.key, event.mod
    if key == pygame.K_ESCAPE:
        rest = c.Answer(False) if state.question is not None else c.Cancel()
        return [hs.Stop(), rest]
    if state.question is not None or state.entry is not None or state.timeline is None:
        return None
    ctrl = bool(mods & (pygame.KMOD_CTRL | pygame.KMOD_META))
    shift = bool(mods & pygame.KMOD_SHIFT)
    if ctrl:
        return _ctrl(key, shift, state)
    if mods & pygame.KMOD_ALT:
        return None
    if key == pygame.K_F7:
        return [c.BeginEntry(EntryPurpose.KEY_HOLD)]
    if key in (pygame.K_HOME, pygame.K_END):
        return [te.Scrub(0.0 if key == pygame.K_HOME else state.timeline.duration)]
    if key in _SIMPLE:
        plain, shifted = _SIMPLE[key]
        command = shifted if shift and shifted is not None else plain
        return [command]
    return None
