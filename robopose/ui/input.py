"""pygame events → commands, through the panels. The only place that reads pygame events.

:class:`InputMapper` keeps the little state input needs (the last click, for double-clicks, the
cursor position, for the wheel, Shift) and turns each event into a :class:`~robopose.ui.panel.Key`
or :class:`~robopose.ui.panel.Pointer` that it offers to the panels, topmost first, until one
answers; time comes in as an argument, so tests drive it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.panel import Key, Panel, Pointer, PointerKind
from robopose.ui.panels import PANELS
from robopose.ui.state import EditorState

DOUBLE_CLICK_S = 0.35  # [s] the most time between the two presses of a double-click
DOUBLE_CLICK_PX = 6.0  # [px] the most the cursor may move between them

_BUTTONS = {1: c.Button.LEFT, 2: c.Button.MIDDLE, 3: c.Button.RIGHT}


@dataclass
class _Click:
    time: float
    x: float
    y: float
    button: int


class InputMapper:
    """Translates pygame events into commands, given the state they will apply to and the
    window's ``panels`` (in drawing order)."""

    def __init__(self, panels: Sequence[Panel] = PANELS) -> None:
        self.panels = tuple(p for p in reversed(panels) if p.interactive)  # topmost first
        self._last_click: _Click | None = None
        self._cursor = (0.0, 0.0)
        self._shift = False  # held, as seen in key events (mouse events carry no modifiers)
        # The text of the last key pressed while no prompt was open: SDL sends it as a
        # TEXTINPUT right after the KEYDOWN, and when that key opened a prompt it is not input.
        self._key_text: str | None = None

    def translate(self, event: pygame.event.Event, now: float,
                  state: EditorState) -> list[Command]:
        """The commands for ``event`` at time ``now`` [s] (often none, sometimes two)."""
        kind = event.type
        if kind == pygame.QUIT:
            return [c.RequestQuit()]
        if kind == pygame.VIDEORESIZE:
            return [c.Resize(event.w, event.h)]
        if kind == pygame.MOUSEMOTION:
            x, y = event.pos
            self._cursor = (float(x), float(y))
            return self._pointer(Pointer(PointerKind.MOTION, *self._cursor), state)
        if kind == pygame.MOUSEBUTTONDOWN:
            return self._press(event, now, state)
        if kind == pygame.MOUSEBUTTONUP and event.button in _BUTTONS:
            x, y = event.pos
            return self._pointer(Pointer(PointerKind.RELEASE, float(x), float(y),
                                         _BUTTONS[event.button]), state)
        if kind == pygame.MOUSEWHEEL:
            steps = getattr(event, "precise_y", event.y)
            if not steps:
                return []
            return self._pointer(Pointer(PointerKind.WHEEL, *self._cursor, steps=float(steps)),
                                 state)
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
            mods = event.mod
            key = Key(event.key, ctrl=bool(mods & (pygame.KMOD_CTRL | pygame.KMOD_META)),
                      shift=bool(mods & pygame.KMOD_SHIFT), alt=bool(mods & pygame.KMOD_ALT))
            return self._key(key, state)
        return []

    def _press(self, event: pygame.event.Event, now: float, state: EditorState) -> list[Command]:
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
            return self._pointer(Pointer(PointerKind.DOUBLE, x, y, button), state)
        self._last_click = _Click(now, x, y, event.button)
        return self._pointer(Pointer(PointerKind.PRESS, x, y, button, self._shift), state)

    def _pointer(self, pointer: Pointer, state: EditorState) -> list[Command]:
        for panel in self.panels:
            out = panel.pointer(pointer, state)
            if out is not None:
                return out
        return []

    def _key(self, key: Key, state: EditorState) -> list[Command]:
        for panel in self.panels:
            out = panel.key(key, state)
            if out is not None:
                return out
        return []
