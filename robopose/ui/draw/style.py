"""Colours and sizes of the drawing, shared by the renderer and the editor (no pygame needed)."""

from __future__ import annotations

from dataclasses import dataclass

Colour = tuple[int, int, int]


def mix(a: Colour, b: Colour, t: float) -> Colour:
    """``a`` moved a fraction ``t`` (0..1) of the way toward ``b``."""
    return tuple(round(x + (y - x) * t) for x, y in zip(a, b))  # type: ignore[return-value]


@dataclass(frozen=True)
class Theme:
    """The palette: a dark background with light links and one hue per kind of thing."""

    background: Colour = (24, 27, 34)
    grid: Colour = (40, 45, 55)
    grid_major: Colour = (56, 63, 76)
    axis_x: Colour = (214, 88, 88)
    axis_y: Colour = (96, 190, 110)
    axis_z: Colour = (88, 140, 230)
    link: Colour = (206, 212, 224)
    link_edge: Colour = (70, 78, 92)
    base: Colour = (120, 128, 142)
    revolute: Colour = (86, 156, 255)
    prismatic: Colour = (255, 164, 72)
    fixed: Colour = (150, 154, 162)
    joint_core: Colour = (24, 27, 34)
    limit_arc: Colour = (112, 126, 150)
    at_limit: Colour = (255, 72, 72)
    selected: Colour = (255, 236, 120)
    hovered: Colour = (255, 255, 255)
    effector: Colour = (90, 222, 150)
    target: Colour = (255, 92, 190)
    unreachable: Colour = (255, 72, 72)
    residual: Colour = (255, 214, 96)
    label: Colour = (200, 206, 218)
    text_dim: Colour = (146, 154, 168)  # 5.5:1 on the panel, 6:1 on the background
    panel: Colour = (32, 36, 45)
    panel_edge: Colour = (52, 58, 70)
    ghost_fade: float = 0.78  # how far a ghost's colours fade toward the background


@dataclass(frozen=True)
class DrawOptions:
    """What to draw and how: toggles, and ``unit`` [px], the size every width is a multiple of.

    ``unit`` None scales with the surface: 1 px per 720 px of its shorter side.
    """

    antialias: bool = True
    grid: bool = True
    labels: bool = True
    limits: bool = True
    unit: float | None = None

    def unit_for(self, width: int, height: int) -> float:
        if self.unit is not None:
            return self.unit
        return max(0.75, min(width, height) / 720.0)


DEFAULT_THEME = Theme()
DEFAULT_OPTIONS = DrawOptions()
