"""A drawing kept between frames: the strip's and the dope sheet's keys change only when the
animation, the selection or the view does, so they are drawn into a surface once and blitted
while the playhead moves, a drag goes on or the arm plays."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pygame


class Layer:
    """One cached drawing, made again when its key changes. The key's first item is compared
    by identity (an immutable timeline: comparing 200 key frames would cost what drawing
    does), the rest by equality."""

    def __init__(self) -> None:
        self._key: tuple[Any, ...] | None = None
        self._surface: pygame.Surface | None = None

    def get(self, key: tuple[Any, ...], size: tuple[int, int],
            draw: Callable[[pygame.Surface], None]) -> pygame.Surface:
        """The surface of ``size`` [px] that ``draw`` makes for ``key``."""
        old = self._key
        if (self._surface is None or self._surface.get_size() != size or old is None
                or old[0] is not key[0] or old[1:] != key[1:]):
            self._surface = pygame.Surface(size)
            draw(self._surface)
            self._key = key
        return self._surface
