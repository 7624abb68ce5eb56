"""The desktop's clipboard (through SDL, via ``pygame.scrap``), so a pose copied in the editor
pastes into a text editor and back. Where the system has none (no display, the dummy video
driver of the tests, a window system SDL cannot reach) it keeps the text itself and says so:
:meth:`SystemClipboard.put` returns whether the system took it.
"""

from __future__ import annotations

import pygame

from robopose.ui.clipboard import MemoryClipboard

_TEXT_TYPES = ("text/plain;charset=utf-8", "UTF8_STRING", "text/plain", "TEXT", "STRING")


class SystemClipboard:
    """The desktop's clipboard, falling back to one of its own; needs the window open."""

    def __init__(self) -> None:
        self._own = MemoryClipboard()
        self._shared = False  # whether the text held last went to the system

    def _ready(self) -> bool:
        try:
            if not pygame.scrap.get_init():
                pygame.scrap.init()
            return True
        except pygame.error:
            return False

    def put(self, text: str) -> bool:
        self._own.put(text)
        self._shared = False
        if self._ready():
            try:
                pygame.scrap.put(pygame.SCRAP_TEXT, text.encode("utf-8"))
                self._shared = True
            except pygame.error:
                pass
        return self._shared

    def get(self) -> str | None:
        if self._ready():
            for kind in (pygame.SCRAP_TEXT, *_TEXT_TYPES):
                try:
                    data = pygame.scrap.get(kind)
                except pygame.error:
                    continue
                if data:
                    return data.decode("utf-8", errors="replace").rstrip("\x00")
            if self._shared:  # the system took our text and now holds none: it was cleared
                return None
        return self._own.get()
