"""Antialiased drawing primitives on a pygame Surface: thick lines, discs, rings, dashes, text.

pygame's own ``draw.line`` has no antialiasing and ``draw.aaline`` no width, so thick lines are
filled quadrilaterals with antialiased edges and round caps (``pygame.gfxdraw``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
import pygame
import pygame.gfxdraw

from robopose.ui.draw.style import Colour

Point = Sequence[float]  # (x, y) [px]: a pair, or a row of pixels()

# gfxdraw takes 16-bit coordinates; anything projected far outside the surface is clamped.
_LIMIT = 30000
MAX_DASHES = 40  # per dashed line, however long it is


def _i(v: float) -> int:
    v = float(v)  # numpy scalars round far slower than floats
    if v >= 0.0:
        return int(v + 0.5) if v < _LIMIT else _LIMIT
    return -int(0.5 - v) if v > -_LIMIT else -_LIMIT


def pixels(points: np.ndarray) -> list[list[int]]:
    """Screen points (N, 2) as integer pixel pairs, clamped to what gfxdraw accepts."""
    return np.clip(np.rint(points), -_LIMIT, _LIMIT).astype(int).tolist()


def line(
    surface: pygame.Surface,
    colour: Colour,
    a: Point,
    b: Point,
    width: float,
    aa: bool,
    caps: bool = True,
) -> None:
    """A line of ``width`` [px] from ``a`` to ``b``, with round ends unless ``caps`` is False."""
    if width <= 1.5:
        if aa:
            pygame.draw.aaline(surface, colour, a, b)
        else:
            pygame.draw.line(surface, colour, a, b, 1)
        return
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    half = width / 2.0
    if length > 1e-6:
        nx, ny = -dy / length * half, dx / length * half
        quad = [
            (_i(a[0] + nx), _i(a[1] + ny)),
            (_i(b[0] + nx), _i(b[1] + ny)),
            (_i(b[0] - nx), _i(b[1] - ny)),
            (_i(a[0] - nx), _i(a[1] - ny)),
        ]
        if aa:
            pygame.gfxdraw.aapolygon(surface, quad, colour)
            pygame.gfxdraw.filled_polygon(surface, quad, colour)
        else:
            pygame.draw.polygon(surface, colour, quad)
    if caps:
        disc(surface, colour, a, half, aa)
        disc(surface, colour, b, half, aa)


def polyline(
    surface: pygame.Surface, colour: Colour, points: Sequence[Point], width: float, aa: bool
) -> None:
    """Connected lines through ``points``."""
    if len(points) < 2:
        return
    if width < 3.0:
        # Thin paths (arcs, rims): a plain wide polyline smoothed by an antialiased centre line
        # costs a fraction of joining round-capped quads.
        pts = [(_i(x), _i(y)) for x, y in points]
        if width > 1.5:
            pygame.draw.lines(surface, colour, False, pts, round(width))
        if aa:
            pygame.draw.aalines(surface, colour, False, pts)
        elif width <= 1.5:
            pygame.draw.lines(surface, colour, False, pts, 1)
        return
    for a, b in itertools.pairwise(points):
        line(surface, colour, a, b, width, aa)


def dashed(
    surface: pygame.Surface,
    colour: Colour,
    a: Point,
    b: Point,
    width: float,
    dash: float,
    aa: bool,
) -> None:
    """A dashed line: ``dash`` [px] on, ``dash`` off (longer dashes on very long lines)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    if length < 1e-6:
        return
    dash = max(dash, length / (2 * MAX_DASHES))
    ux, uy = dx / length, dy / length
    s = 0.0
    while s < length:
        e = min(s + dash, length)
        line(surface, colour, (a[0] + ux * s, a[1] + uy * s), (a[0] + ux * e, a[1] + uy * e),
             width, aa, caps=False)
        s += 2 * dash


def disc(surface: pygame.Surface, colour: Colour, centre: Point, radius: float, aa: bool) -> None:
    """A filled circle of ``radius`` [px]."""
    x, y, r = _i(centre[0]), _i(centre[1]), max(1, round(radius))
    if aa:
        pygame.gfxdraw.aacircle(surface, x, y, r, colour)
        pygame.gfxdraw.filled_circle(surface, x, y, r, colour)
    else:
        pygame.draw.circle(surface, colour, (x, y), r)


def ring(
    surface: pygame.Surface, colour: Colour, centre: Point, radius: float, width: float, aa: bool
) -> None:
    """A circle outline of ``radius`` [px] and line ``width`` [px]."""
    x, y = _i(centre[0]), _i(centre[1])
    r, w = max(1, round(radius)), max(1, round(width))
    pygame.draw.circle(surface, colour, (x, y), r, w)
    if aa:
        pygame.gfxdraw.aacircle(surface, x, y, r, colour)
        if w > 1:
            pygame.gfxdraw.aacircle(surface, x, y, r - w + 1, colour)


def polygon(surface: pygame.Surface, colour: Colour, points: Sequence[Point], aa: bool) -> None:
    pts = [(_i(x), _i(y)) for x, y in points]
    if aa:
        pygame.gfxdraw.aapolygon(surface, pts, colour)
        pygame.gfxdraw.filled_polygon(surface, pts, colour)
    else:
        pygame.draw.polygon(surface, colour, pts)


@lru_cache(maxsize=8)
def font(size: int) -> pygame.font.Font:
    """pygame's bundled default font at ``size`` [px] (initialises the font module if needed)."""
    if not pygame.font.get_init():
        pygame.font.init()
    return pygame.font.Font(None, size)


@lru_cache(maxsize=1024)
def _text_surface(text: str, size: int, colour: Colour, aa: bool) -> pygame.Surface:
    return font(size).render(text, aa, colour)


def text_width(message: str, size: int) -> int:
    """How wide [px] :func:`text` draws ``message`` at ``size``."""
    return font(int(size)).size(message)[0]


def text(
    surface: pygame.Surface,
    message: str,
    at: Point,
    size: int,
    colour: Colour,
    aa: bool = True,
    anchor: str = "topleft",
    halo: Colour | None = None,
) -> pygame.Rect:
    """Blit ``message`` with its rect's ``anchor`` (a pygame.Rect attribute) at ``at``.

    ``halo`` draws a one-pixel rim of that colour around the letters. Returns the text's rect.
    """
    if halo is None:
        rendered = _text_surface(message, int(size), tuple(colour), aa)
        rect = rendered.get_rect(**{anchor: (int(at[0]), int(at[1]))})
        surface.blit(rendered, rect)
        return rect
    rendered = _halo_surface(message, int(size), tuple(colour), tuple(halo), aa)
    rect = rendered.get_rect(**{anchor: (int(at[0]), int(at[1]))})
    surface.blit(rendered, rect)
    return rect.inflate(-2, -2)


@lru_cache(maxsize=512)
def _halo_surface(text: str, size: int, colour: Colour, halo: Colour, aa: bool) -> pygame.Surface:
    """Text with a one-pixel rim of ``halo``, which keeps it readable over same-coloured links."""
    rim = _text_surface(text, size, halo, aa)
    w, h = rim.get_size()
    out = pygame.Surface((w + 2, h + 2), pygame.SRCALPHA)
    for dx, dy in ((0, 1), (2, 1), (1, 0), (1, 2), (0, 0), (2, 2), (0, 2), (2, 0)):
        out.blit(rim, (dx, dy))
    out.blit(_text_surface(text, size, colour, aa), (1, 1))
    return out
