"""The dialogs over the window as a panel: a yes/no question, a typed entry, the help overlay.

While a question or an entry is open it takes every key (characters come as text input, see
:mod:`robopose.ui.input`) and every click, so nothing beneath it acts.
"""

from __future__ import annotations

from functools import lru_cache

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.style import Theme
from robopose.ui.panel import Help, Key, Pointer, PointerKind, Rect
from robopose.ui.state import EditorState, Question

_YES = (pygame.K_y, pygame.K_RETURN, pygame.K_KP_ENTER)
_NO = (pygame.K_n, pygame.K_ESCAPE)
_ENTER = (pygame.K_RETURN, pygame.K_KP_ENTER)
# Questions whose "yes" throws unsaved work away: Enter does not answer them yes.
_DISCARDING = (Question.DISCARD_ANIMATION_OPEN, Question.DISCARD_ANIMATION_NEW)


def _answer(key: int, question: Question) -> list[Command]:
    """The commands a key answers ``question`` with (none: the key does nothing there)."""
    if question is Question.QUIT:  # Y and N would be ambiguous here: the keys say what they do
        if key in (*_ENTER, pygame.K_s):
            return [c.SaveAndQuit()]
        if key == pygame.K_d:
            return [c.Answer(True)]
        return [c.Answer(False)] if key == pygame.K_ESCAPE else []
    if key in _NO:
        return [c.Answer(False)]
    if question in _DISCARDING:
        return [c.Answer(True)] if key in (pygame.K_y, pygame.K_d) else []
    return [c.Answer(True)] if key in _YES else []


def answer_keys(question: Question) -> str:
    """The keys line under ``question``."""
    if question is Question.QUIT:
        return "S / Enter: save and quit      D: discard and quit      Esc: cancel"
    if question in _DISCARDING:
        return "Y: discard them      N / Esc: keep them"
    return "Y / Enter: yes      N / Esc: no"


@lru_cache(maxsize=2)
def _shade(size: tuple[int, int], alpha: int) -> pygame.Surface:
    shade = pygame.Surface(size, pygame.SRCALPHA)
    shade.fill((0, 0, 0, alpha))
    return shade


def _box(surface: pygame.Surface, lines: list[tuple[str, tuple[int, int, int]]], theme: Theme,
         width: int) -> None:
    """A centred dialog with ``lines`` of (text, colour)."""
    w, h = surface.get_size()
    height = 28 * len(lines) + 24
    rect = pygame.Rect((w - width) // 2, (h - height) // 2, width, height)
    pygame.draw.rect(surface, theme.panel, rect, border_radius=8)
    pygame.draw.rect(surface, theme.selected, rect, 2, border_radius=8)
    for k, (text, colour) in enumerate(lines):
        pr.text(surface, text, (rect.x + 18, rect.y + 14 + 28 * k), 22, colour)


def _help(surface: pygame.Surface, entries: Help, theme: Theme) -> None:
    w, h = surface.get_size()
    surface.blit(_shade((w, h), 228), (0, 0))
    x, y = 40, 30
    pr.text(surface, "robopose edit: keys and mouse", (x, y), 28, theme.selected)
    y += 40
    # One column when it fits, else two in a smaller font.
    size, line, key_w = (20, 23, 330) if y + 23 * len(entries) + 40 <= h else (16, 18, 250)
    rows = len(entries) if size == 20 else -(-len(entries) // 2)
    column_w = (w - 2 * x) // 2
    for k, (keys, action) in enumerate(entries):
        cx, cy = x + (k // rows) * column_w, y + (k % rows) * line
        pr.text(surface, keys, (cx, cy), size, theme.label)
        pr.text(surface, action, (cx + key_w, cy), size, theme.text_dim)
    pr.text(surface, "H or Esc closes this help", (x, y + rows * line + 10), 20, theme.selected)


class Dialogs:
    """The open question or entry (modal), and the help overlay listing ``entries``."""

    help: Help = ()  # its keys (H, Esc) are in the editor's list
    interactive = True

    def __init__(self, entries: Help = ()) -> None:
        self.entries = entries

    def rect(self, state: EditorState) -> Rect | None:
        if state.question is None and state.entry is None and not state.help:
            return None
        return (0, 0, state.layout.width, state.layout.height)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        if state.question is not None:
            return _answer(key.key, state.question)
        if state.entry is not None:
            if key.key in (pygame.K_RETURN, pygame.K_KP_ENTER):
                return [c.EntryCommit()]
            if key.key == pygame.K_BACKSPACE:
                return [c.EntryBackspace()]
            return [c.Cancel()] if key.key == pygame.K_ESCAPE else []
        return None

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        modal = state.question is not None or state.entry is not None
        if modal and pointer.kind is not PointerKind.MOTION:
            return []  # a click does not reach what the dialog covers
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        if state.help:
            _help(surface, self.entries, theme)
        if state.question is not None:
            _box(surface, [(state.question.value, theme.label),
                           (answer_keys(state.question), theme.text_dim)], theme, 680)
        elif state.entry is not None:
            _box(surface, [(f"Type the {state.entry.purpose.value}:", theme.label),
                           (state.entry.text + "_", theme.selected),
                           ("Enter: apply      Esc: cancel", theme.text_dim)], theme, 620)
