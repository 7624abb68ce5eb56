"""The backdrop of a view: background, ground grid, world axes and base, cached per camera."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pygame

from robopose.ui.draw import primitives as pr
from robopose.ui.draw.camera import Camera
from robopose.ui.draw.style import Theme, mix


def nice_step(minimum: float) -> float:
    """The smallest of 1, 2, 5 × 10^k that is at least ``minimum`` (> 0)."""
    exponent = math.floor(math.log10(minimum))
    for m in (1.0, 2.0, 5.0, 10.0):
        step = m * 10.0**exponent
        if step >= minimum * (1 - 1e-9):
            return step
    return 10.0 ** (exponent + 1)


def grid_plane(camera: Camera) -> int:
    """The world axis (0 x, 1 y, 2 z) normal to the grid: the coordinate plane facing the camera."""
    back = np.abs(camera.back)
    best = 2
    for axis in (1, 0):  # ties go to the ground plane
        if back[axis] > back[best] + 1e-6:
            best = axis
    return best


def draw_grid(
    surface: pygame.Surface, camera: Camera, extent: float, theme: Theme, unit: float, aa: bool
) -> None:
    """A square grid through the origin, ``extent`` [m] each way, plus the world axes."""
    normal = grid_plane(camera)
    u_axis, v_axis = [a for a in (0, 1, 2) if a != normal]
    ppm = camera.pixels_per_metre(np.zeros(3))
    step = nice_step(max(28.0 * unit / max(ppm, 1e-9), 1e-4))
    count = min(math.ceil(extent / step), 80)
    span = count * step
    offsets = np.arange(-count, count + 1) * step
    lines = []
    for axis, other in ((u_axis, v_axis), (v_axis, u_axis)):
        for k, off in enumerate(offsets):
            a, b = np.zeros(3), np.zeros(3)
            a[axis], b[axis] = off, off
            a[other], b[other] = -span, span
            major = (k - count) % 5 == 0
            lines.append((a, b, major))
    ends = camera.project(np.array([p for a, b, _ in lines for p in (a, b)]))
    for i, (_, _, major) in enumerate(lines):
        colour = theme.grid_major if major else theme.grid
        pr.line(surface, colour, tuple(ends[2 * i]), tuple(ends[2 * i + 1]), 1.0, aa)
    # World axes from the origin, a fifth of the grid long.
    length = max(span / 5.0, step)
    origin = camera.project(np.zeros((1, 3)))[0]
    tips = camera.project(np.eye(3) * length)
    for tip, colour in zip(tips, (theme.axis_x, theme.axis_y, theme.axis_z)):
        if np.hypot(*(tip - origin)) > 2.0:
            pr.line(surface, colour, tuple(origin), tuple(tip), 2.0 * unit, aa)


def draw_base(
    surface: pygame.Surface, camera: Camera, reach: float, theme: Theme, unit: float, aa: bool
) -> None:
    """The base: a disc on the ground (z = 0) around the origin."""
    radius = max(0.06 * reach, 1e-3)
    angles = np.linspace(0.0, 2 * math.pi, 33)[:-1]
    disc3 = np.column_stack((np.cos(angles), np.sin(angles), np.zeros(32))) * radius
    outline = [tuple(p) for p in camera.project(disc3)]
    pr.polygon(surface, mix(theme.base, theme.background, 0.6), outline, aa)
    pr.polyline(surface, theme.base, [*outline, outline[0]], 2.0 * unit, aa)


@lru_cache(maxsize=4)
def backdrop(
    size: tuple[int, int],
    camera: Camera,
    reach: float,
    theme: Theme,
    unit: float,
    aa: bool,
    grid: bool,
) -> pygame.Surface:
    """The background, grid and base for one camera: drawn once, blitted every frame."""
    surface = pygame.Surface(size)
    surface.fill(theme.background)
    if grid:
        draw_grid(surface, camera, max(reach * 1.25, 0.05), theme, unit, aa)
    draw_base(surface, camera, reach, theme, unit, aa)
    return surface
