"""The :class:`Panel` protocol: a part of the editor window that lays itself out, draws a state,
and turns the input that lands on it into commands.

The app loop holds one sequence of panels (:data:`robopose.ui.panels.PANELS`, in drawing
order). Input goes to the interactive ones topmost first: the input mapper offers each key
press (:class:`Key`) and pointer action (:class:`Pointer`) to one panel after another until one
answers with commands (an empty list: taken, nothing to do; ``None``: not mine). Drawing goes
bottom up, each panel reading the state and never changing it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Protocol

import pygame

from robopose.ui.commands import Button, Command
from robopose.ui.draw.style import Theme
from robopose.ui.state import EditorState

Rect = tuple[int, int, int, int]  # x, y, width, height [px]
Help = tuple[tuple[str, str], ...]  # (keys, what they do) for the help overlay


@dataclass(frozen=True)
class Key:
    """A key press: the pygame key code and the modifiers held (Ctrl includes Cmd)."""

    key: int
    ctrl: bool = False
    shift: bool = False
    alt: bool = False


class PointerKind(Enum):
    PRESS = "press"
    MOTION = "motion"
    RELEASE = "release"
    DOUBLE = "double-click"
    WHEEL = "wheel"


@dataclass(frozen=True)
class Pointer:
    """A pointer action at (x, y) [px, window]: which button, Shift held, wheel steps."""

    kind: PointerKind
    x: float
    y: float
    button: Button = Button.LEFT
    shift: bool = False
    steps: float = 0.0  # > 0 zooms in


def in_rect(rect: Rect | None, x: float, y: float) -> bool:
    if rect is None:
        return False
    rx, ry, rw, rh = rect
    return rx <= x < rx + rw and ry <= y < ry + rh


class Panel(Protocol):
    """One part of the editor window."""

    help: Help  # its keys, for the help overlay
    interactive: bool  # whether it takes input at all (the input mapper skips it if not)

    def rect(self, state: EditorState) -> Rect | None:
        """Where the panel is in the window [px], or None while it is not shown."""

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        """The commands for a key press, or None when the key is not this panel's."""

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        """The commands for a pointer action, or None when it is not this panel's."""

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        """Draw ``state`` onto the window ``surface``."""
