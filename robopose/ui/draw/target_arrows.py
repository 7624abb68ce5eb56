"""A target's direction drawn as an arrow from the target (its geometry in
:mod:`robopose.ui.draw.aim`), the effector's own axis beside it, and the angle left between them."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Protocol

import numpy as np
import pygame

from robopose.model import JointTree, Pose
from robopose.model.transforms import Vec3
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.aim import arrow_length, arrow_tip, effector_axis
from robopose.ui.draw.camera import Camera
from robopose.ui.draw.style import Theme


class Aimed(Protocol):
    """A target as drawn: its effector, point [m] and unit direction (None: no arrow)."""

    @property
    def effector(self) -> str: ...
    @property
    def position(self) -> Vec3: ...
    @property
    def direction(self) -> Vec3 | None: ...


HEAD = 10.0  # [px] length of the arrow head
TIP_RADIUS = 6.0  # [px] the tip's handle


def _arrow(surface: pygame.Surface, colour, a: np.ndarray, b: np.ndarray, width: float,
           aa: bool) -> None:
    pr.line(surface, colour, tuple(a), tuple(b), width, aa)
    d = b - a
    n = float(np.hypot(*d))
    if n < 1e-6:
        return
    u = d / n
    side = np.array([-u[1], u[0]])
    head = min(HEAD, 0.6 * n)
    left, right = b - u * head + side * head * 0.5, b - u * head - side * head * 0.5
    pr.polygon(surface, colour, [tuple(b), tuple(left), tuple(right)], aa)


def draw_target_arrows(surface: pygame.Surface, camera: Camera, tree: JointTree, pose: Pose,
                       aimed: Iterable[Aimed], selected: str | None, theme: Theme, aa: bool = True) -> None:
    """Each directed target's arrow (of ``aimed``) and tip handle, its effector's axis as a thin line of the
    same length from the effector, and the angle between them beside the tip."""
    length = arrow_length(tree)
    for target in aimed:
        effector, position, direction = target.effector, target.position, target.direction
        if direction is None:
            continue
        tip = arrow_tip(tree, position, direction)
        at, axis = effector_axis(tree, pose, effector)
        start, end = camera.project(np.array([position, tip]))
        base, reached = camera.project(np.array([at, at + length * axis]))
        pr.line(surface, theme.residual, tuple(base), tuple(reached), 1.5, aa)
        colour = theme.selected if effector == selected else theme.target
        _arrow(surface, colour, start, end, 2.5, aa)
        pr.disc(surface, colour, tuple(end), TIP_RADIUS, aa)
        angle = math.acos(min(1.0, max(-1.0, float(axis @ np.asarray(direction)))))
        pr.text(surface, f"{math.degrees(angle):.1f}°", (end[0] + 10, end[1] - 10), 16,
                theme.residual, aa, "bottomleft", theme.background)
