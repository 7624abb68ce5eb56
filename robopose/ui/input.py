"""pygame events → editor commands. The only place that knows keys and mouse buttons.

:class:`InputMapper` keeps the little state input needs (the last click, for double-clicks, and
the cursor position, for the wheel); time comes in as an argument, so tests drive it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pygame

from robopose.ui import commands as c
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.state import EditorState, EntryPurpose

DOUBLE_CLICK_S = 0.35  # [s] the most time between the two presses of a double-click
DOUBLE_CLICK_PX = 6.0  # [px] the most the cursor may move between them

# Every key and mouse action, for the help overlay (kept next to the mapping it describes).
HELP: tuple[tuple[str, str], ...] = (
    ("left drag on a joint", "turn it (revolute) or slide it (prismatic)"),
    ("left drag on a link", "turn the joint it hangs from"),
    ("left drag on a target", "move the target; the solver follows"),
    ("left drag elsewhere", "orbit the view"),
    ("right / middle / shift+left drag", "pan the view"),
    ("wheel", "zoom about the cursor"),
    ("double-click left", "target for the nearest effector, at the cursor"),
    ("double-click right", "remove the target under the cursor"),
    ("Tab, Shift+Tab, Up, Down", "select the next / previous joint"),
    ("Left, Right (+Shift)", "nudge the selected joint: 1° or 1 mm (10° or 5 mm)"),
    ("Enter", "type the selected joint's value (° or mm)"),
    ("Space / Shift+Space", "one CCD sweep / solve to a fixed point"),
    ("C", "avoid collisions when solving targets: on / off"),
    ("W, Shift+W, Alt+W", "selected target's weight ×2, ÷2, typed"),
    ("Delete", "remove the selected target"),
    ("1 2 3 4 5, F", "front, side, top, iso, perspective view; fit the arm"),
    ("P, L / Shift+L, A", "save pose as...; next / previous library pose; apply it"),
    ("R, X, M", "rename / delete the library pose; mirror the current pose"),
    ("Insert or Ctrl+N", "add a child joint to the selected joint"),
    ("Ctrl+Delete", "remove the selected joint and its subtree"),
    ("F2, K", "rename the selected joint; change its kind"),
    ("F3, F4, F5, F6", "set axis, origin, limits; add or move an effector"),
    ("Ctrl+Z, Ctrl+Y", "undo, redo"),
    ("Ctrl+S", "save the arm config (poses included)"),
    ("H or F1", "this help"),
    ("Esc", "cancel / close"),
    ("Ctrl+Q", "quit"),
)

_BUTTONS = {1: c.Button.LEFT, 2: c.Button.MIDDLE, 3: c.Button.RIGHT}
_VIEWS = {
    pygame.K_1: ViewPreset.FRONT,
    pygame.K_2: ViewPreset.SIDE,
    pygame.K_3: ViewPreset.TOP,
    pygame.K_4: ViewPreset.ISO,
    pygame.K_5: ViewPreset.PERSPECTIVE,
}
_ENTRY_KEYS = {
    pygame.K_F2: EntryPurpose.JOINT_RENAME,
    pygame.K_F3: EntryPurpose.JOINT_AXIS,
    pygame.K_F4: EntryPurpose.JOINT_ORIGIN,
    pygame.K_F5: EntryPurpose.JOINT_LIMITS,
    pygame.K_F6: EntryPurpose.EFFECTOR,
    pygame.K_RETURN: EntryPurpose.JOINT_VALUE,
    pygame.K_KP_ENTER: EntryPurpose.JOINT_VALUE,
    pygame.K_p: EntryPurpose.POSE_NAME,
    pygame.K_r: EntryPurpose.POSE_RENAME,
}


@dataclass
class _Click:
    time: float
    x: float
    y: float
    button: int


class InputMapper:
    """Translates pygame events into commands, given the state they will apply to."""

    def __init__(self) -> None:
        self._last_click: _Click | None = None
        self._cursor = (0.0, 0.0)
        self._shift = False  # held, as seen in key events (mouse events carry no modifiers)
        # The text of the last key pressed while no prompt was open: SDL sends it as a
        # TEXTINPUT right after the KEYDOWN, and when that key opened a prompt it is not input.
        self._key_text: str | None = None

    def translate(self, event: pygame.event.Event, now: float, state: EditorState) -> list:
        """The commands for ``event`` at time ``now`` [s] (often none, sometimes two)."""
        kind = event.type
        if kind == pygame.QUIT:
            return [c.RequestQuit()]
        if kind in (pygame.VIDEORESIZE,):
            return [c.Resize(event.w, event.h)]
        if kind == pygame.MOUSEMOTION:
            self._cursor = tuple(float(v) for v in event.pos)
            return [c.Motion(*self._cursor)]
        if kind == pygame.MOUSEBUTTONDOWN:
            return self._press(event, now)
        if kind == pygame.MOUSEBUTTONUP and event.button in _BUTTONS:
            x, y = event.pos
            return [c.Release(float(x), float(y), _BUTTONS[event.button])]
        if kind == pygame.MOUSEWHEEL:
            steps = getattr(event, "precise_y", event.y)
            return [c.Wheel(*self._cursor, float(steps))] if steps else []
        if kind == pygame.TEXTINPUT:
            opener, self._key_text = self._key_text, None
            if state.entry is None or event.text == opener:
                return []
            return [c.EntryInput(event.text)]
        if kind in (pygame.KEYDOWN, pygame.KEYUP) and event.key in (pygame.K_LSHIFT,
                                                                     pygame.K_RSHIFT):
            self._shift = kind == pygame.KEYDOWN
            return []
        if kind == pygame.KEYDOWN:
            self._key_text = (getattr(event, "unicode", "") or None) if state.entry is None else None
            return self._key(event, state)
        return []

    def _press(self, event, now: float) -> list:
        if event.button not in _BUTTONS:
            return []
        x, y = (float(v) for v in event.pos)
        self._cursor = (x, y)
        last = self._last_click
        button = _BUTTONS[event.button]
        if (
            last is not None
            and last.button == event.button
            and now - last.time <= DOUBLE_CLICK_S
            and math.hypot(x - last.x, y - last.y) <= DOUBLE_CLICK_PX
        ):
            self._last_click = None  # a third click starts a new pair
            return [c.DoubleClick(x, y, button)]
        self._last_click = _Click(now, x, y, event.button)
        return [c.Press(x, y, button, self._shift)]

    def _key(self, event, state: EditorState) -> list:
        from robopose.ui.timeline.keys import panel_keys

        panel = panel_keys(event, state)  # the timeline and hardware panels' keys, Esc's stop
        if panel is not None:
            return panel
        key, mods = event.key, event.mod
        ctrl = bool(mods & (pygame.KMOD_CTRL | pygame.KMOD_META))
        shift = bool(mods & pygame.KMOD_SHIFT)
        alt = bool(mods & pygame.KMOD_ALT)
        if state.question is not None:
            if key in (pygame.K_y, pygame.K_RETURN, pygame.K_KP_ENTER):
                return [c.Answer(True)]
            if key in (pygame.K_n, pygame.K_ESCAPE):
                return [c.Answer(False)]
            return []
        if state.entry is not None:
            if key in (pygame.K_RETURN, pygame.K_KP_ENTER):
                return [c.EntryCommit()]
            if key == pygame.K_BACKSPACE:
                return [c.EntryBackspace()]
            if key == pygame.K_ESCAPE:
                return [c.Cancel()]
            return []  # characters arrive as TEXTINPUT events
        if key == pygame.K_ESCAPE:
            return [c.Cancel()]
        if ctrl:
            return self._ctrl_key(key, shift)
        if key == pygame.K_w:
            if alt:
                return [c.BeginEntry(EntryPurpose.TARGET_WEIGHT)]
            return [c.ScaleWeight(0.5 if shift else 2.0)]
        if key in _ENTRY_KEYS:
            return [c.BeginEntry(_ENTRY_KEYS[key])]
        simple = {
            pygame.K_TAB: c.SelectJoint(-1 if shift else 1),
            pygame.K_UP: c.SelectJoint(-1),
            pygame.K_DOWN: c.SelectJoint(1),
            pygame.K_LEFT: c.Nudge(-1, shift),
            pygame.K_RIGHT: c.Nudge(1, shift),
            pygame.K_SPACE: c.SolveFull() if shift else c.SolveStep(),
            pygame.K_DELETE: c.RemoveSelectedTarget(),
            pygame.K_BACKSPACE: c.RemoveSelectedTarget(),
            pygame.K_f: c.FitView(),
            pygame.K_l: c.LibrarySelect(-1 if shift else 1),
            pygame.K_a: c.LibraryApply(),
            pygame.K_x: c.LibraryDelete(),
            pygame.K_m: c.MirrorPose(),
            pygame.K_INSERT: c.AddChildJoint(),
            pygame.K_k: c.CycleKind(),
            pygame.K_c: c.ToggleAvoidance(),
            pygame.K_h: c.ToggleHelp(),
            pygame.K_F1: c.ToggleHelp(),
        }
        if key in simple:
            return [simple[key]]
        if key in _VIEWS:
            return [c.SetView(_VIEWS[key])]
        return []

    @staticmethod
    def _ctrl_key(key: int, shift: bool) -> list:
        table = {
            pygame.K_z: c.Redo() if shift else c.Undo(),
            pygame.K_y: c.Redo(),
            pygame.K_s: c.Save(),
            pygame.K_q: c.RequestQuit(),
            pygame.K_n: c.AddChildJoint(),
            pygame.K_DELETE: c.RemoveSelectedJoint(),
        }
        return [table[key]] if key in table else []
