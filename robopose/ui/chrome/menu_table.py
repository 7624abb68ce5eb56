"""The one table of the menus and the toolbar: every entry is a label, the key chord that does
the same, and when it is enabled. An entry's commands are what its chord makes when it is sent
through the window's key tables (the panels' ``key``), so a menu entry cannot drift from its
key; an entry without a key (a later addition) carries its own command factory instead.

:data:`KEY_ALIASES` lists the chords that only repeat another entry's (Up for Shift+Tab), and
:data:`POINTER_ONLY` the help lines that are mouse actions, with no key: with the menu entries
they cover every line of the help overlay (a test holds it).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast

import pygame

from robopose.ui.commands import Command
from robopose.ui.panel import Key, Panel
from robopose.ui.state import EditorState

Enabled = Callable[[EditorState], bool]
Factory = Callable[[EditorState], list[Command]]

_NAMES = {
    pygame.K_SPACE: "Space", pygame.K_RETURN: "Enter", pygame.K_ESCAPE: "Esc",
    pygame.K_DELETE: "Delete", pygame.K_INSERT: "Insert", pygame.K_TAB: "Tab",
    pygame.K_LEFT: "Left", pygame.K_RIGHT: "Right", pygame.K_UP: "Up", pygame.K_DOWN: "Down",
    pygame.K_HOME: "Home", pygame.K_END: "End", pygame.K_COMMA: ",", pygame.K_PERIOD: ".",
    pygame.K_LEFTBRACKET: "[", pygame.K_RIGHTBRACKET: "]", pygame.K_BACKSPACE: "Backspace",
    pygame.K_KP_ENTER: "Keypad Enter",
    **{getattr(pygame, f"K_F{n}"): f"F{n}" for n in range(1, 13)},
}


@dataclass(frozen=True)
class Chord:
    """A key with its modifiers."""

    key: int
    ctrl: bool = False
    shift: bool = False
    alt: bool = False

    @property
    def text(self) -> str:
        """As the help and the menus write it: ``Ctrl+Shift+E``, ``Space``, ``,``."""
        name = _NAMES.get(self.key) or pygame.key.name(self.key).upper()
        mods = ("Ctrl+" if self.ctrl else "") + ("Shift+" if self.shift else "")
        return mods + ("Alt+" if self.alt else "") + name

    def as_key(self) -> Key:
        return Key(self.key, self.ctrl, self.shift, self.alt)


def always(state: EditorState) -> bool:
    return True


def route_key(panels: Sequence[Panel], key: Key, state: EditorState) -> list[Command]:
    """The commands ``key`` makes in the window of ``panels`` (drawing order): offered to the
    interactive ones topmost first, as the input mapper does."""
    for panel in reversed(panels):
        if panel.interactive:
            out = panel.key(key, state)
            if out is not None:
                return out
    return []


@dataclass(frozen=True)
class MenuEntry:
    """One menu entry: ``label``, its ``chord`` (None: no key, then ``factory`` makes its
    commands), when it is ``enabled``, and whether it is ``on`` (a toggle shown ticked)."""

    label: str
    chord: Chord | None = None
    enabled: Enabled = always
    factory: Factory | None = None
    on: Callable[[EditorState], bool] | None = None
    key_text: str = ""  # what to show for the key when there is no chord

    @property
    def keys(self) -> str:
        return self.chord.text if self.chord is not None else self.key_text

    def commands(self, state: EditorState, panels: Sequence[Panel]) -> list[Command]:
        """What choosing the entry does in ``state``: its chord through ``panels``' keys."""
        if not self.enabled(state):
            return []
        if self.factory is not None:
            return self.factory(state)
        if self.chord is None:
            return []
        return route_key(panels, self.chord.as_key(), state)


@dataclass(frozen=True)
class Menu:
    title: str
    entries: tuple[MenuEntry | None, ...]  # None: a separator

    @property
    def items(self) -> tuple[MenuEntry, ...]:
        return tuple(e for e in self.entries if e is not None)


def menu_entry(label: str, key: int, *, ctrl: bool = False, shift: bool = False,
               alt: bool = False, enabled: Enabled = always,
               on: Callable[[EditorState], bool] | None = None) -> MenuEntry:
    return MenuEntry(label, Chord(key, ctrl, shift, alt), enabled, on=on)


def extra_entry(label: str, key_text: str, factory: Callable[..., object]) -> MenuEntry:
    """An entry from another table's (label, key text, command factory) line; the factory may
    take the state or nothing, and make one command or a list of them."""
    takes_state = bool(inspect.signature(factory).parameters)

    def make(state: EditorState) -> list[Command]:
        out = factory(state) if takes_state else factory()
        return [cast(Command, o) for o in (out if isinstance(out, list | tuple) else [out])]

    return MenuEntry(label, None, factory=make, key_text=key_text)
