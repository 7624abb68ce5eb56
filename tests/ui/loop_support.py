"""Pieces every test of the editor's real loop uses: a clock that moves on by a fixed step each
time it is read, and a key press posted as SDL posts it (KEYDOWN, then TEXTINPUT for text)."""

import pygame


class FakeClock:
    """The loop's clock: ``step`` [s] further each time it is read (1/60: one frame at 60 Hz;
    0.5 keeps two presses in successive frames from making a double-click)."""

    def __init__(self, step: float = 1 / 60) -> None:
        self.t, self.step = 0.0, step

    def __call__(self) -> float:
        self.t += self.step
        return self.t


def key(k: int, text: str = "", mod: int = 0) -> None:
    """Post a key press; with ``text``, the TEXTINPUT SDL sends after it."""
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))
    if text:
        pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))
