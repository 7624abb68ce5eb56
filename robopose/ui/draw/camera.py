"""A camera that projects 3D world points [m] onto screen pixels; numpy only, no pygame.

World axes follow the robot convention: z up. Screen pixels have x to the right and y down.
The camera looks at ``target`` from the direction given by ``azimuth`` (about world z) and
``elevation`` (above the xy plane), both [rad]:

- front (azimuth 0, elevation 0): looking along +y; screen right is +x, screen up is +z;
- side (azimuth π/2): looking along −x; screen right is +y, screen up is +z;
- top (elevation π/2): looking down −z; screen right is +x, screen up is +y.

An orthographic camera maps ``scale`` pixels to one metre everywhere; a perspective camera sits
``distance`` metres from ``target`` and has that same scale in the plane through ``target``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from enum import Enum
from functools import cached_property

import numpy as np

from robopose.errors import RoboposeError


def point3(values: Iterable[float]) -> tuple[float, float, float]:
    """Three numbers [m] as a plain (x, y, z) tuple of floats."""
    x, y, z = (float(v) for v in values)
    return (x, y, z)

ISO_ELEVATION = math.atan(1.0 / math.sqrt(2.0))  # [rad] true isometric: 35.26°
_MIN_DEPTH = 1e-3  # [m] points closer than this to a perspective camera are pushed out to it


class Projection(str, Enum):
    ORTHOGRAPHIC = "orthographic"
    PERSPECTIVE = "perspective"


class ViewPreset(str, Enum):
    """Named camera directions; ``PERSPECTIVE`` is the isometric direction in perspective."""

    FRONT = "front"
    SIDE = "side"
    TOP = "top"
    ISO = "iso"
    PERSPECTIVE = "perspective"

    @classmethod
    def parse(cls, text: str) -> ViewPreset:
        try:
            return cls(text)
        except ValueError:
            names = ", ".join(v.value for v in cls)
            raise RoboposeError(f"unknown view {text!r}; choose one of {names}") from None

    @property
    def angles(self) -> tuple[float, float]:
        """(azimuth, elevation) [rad] of the preset."""
        return {
            ViewPreset.FRONT: (0.0, 0.0),
            ViewPreset.SIDE: (math.pi / 2, 0.0),
            ViewPreset.TOP: (0.0, math.pi / 2),
            ViewPreset.ISO: (math.pi / 4, ISO_ELEVATION),
            ViewPreset.PERSPECTIVE: (math.pi / 4, ISO_ELEVATION),
        }[self]

    @property
    def projection(self) -> Projection:
        if self is ViewPreset.PERSPECTIVE:
            return Projection.PERSPECTIVE
        return Projection.ORTHOGRAPHIC


@dataclass(frozen=True)
class Camera:
    """A view of the world: direction, centre, zoom and viewport.

    ``azimuth``/``elevation`` [rad] give the direction the camera looks from, ``target`` [m] is
    the world point at the viewport's centre, ``scale`` [px/m] the zoom, ``width``/``height``
    [px] the viewport, ``distance`` [m] the eye-to-target distance for perspective.
    """

    azimuth: float = 0.0
    elevation: float = 0.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    scale: float = 1000.0
    width: int = 1280
    height: int = 720
    projection: Projection = Projection.ORTHOGRAPHIC
    distance: float = 2.0

    # -- basis ---------------------------------------------------------------------------

    @cached_property
    def basis(self) -> np.ndarray:
        """Rows: screen right, screen up, and back (from the target toward the eye), world units."""
        ca, sa = math.cos(self.azimuth), math.sin(self.azimuth)
        ce, se = math.cos(self.elevation), math.sin(self.elevation)
        right = np.array([ca, sa, 0.0])
        back = np.array([sa * ce, -ca * ce, se])
        up = np.cross(back, right)
        basis = np.array([right, up, back])
        basis.setflags(write=False)
        return basis

    @property
    def back(self) -> np.ndarray:
        """Unit vector from the target toward the eye [world]."""
        return self.basis[2]

    @property
    def eye(self) -> np.ndarray:
        """The eye position [m] of a perspective camera."""
        return np.asarray(self.target, dtype=float) + self.distance * self.back

    @property
    def centre(self) -> tuple[float, float]:
        return (self.width / 2.0, self.height / 2.0)

    # -- projection ----------------------------------------------------------------------

    def view_coords(self, points) -> np.ndarray:
        """Points in camera coordinates (right, up, back) relative to the target [m], shape (N, 3)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        return (p - np.asarray(self.target, dtype=float)) @ self.basis.T

    def project(self, points) -> np.ndarray:
        """Screen pixels (x right, y down) of world points, shape (N, 2)."""
        screen, _ = self.project_depth(points)
        return screen

    def project_depth(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Screen pixels, shape (N, 2), and depth [m] (larger is farther from the eye), shape (N,)."""
        v = self.view_coords(points)
        cx, cy = self.centre
        if self.projection is Projection.PERSPECTIVE:
            depth = np.maximum(self.distance - v[:, 2], _MIN_DEPTH)
            k = self.scale * self.distance / depth
        else:
            depth = -v[:, 2]
            k = np.full(len(v), self.scale)
        screen = np.column_stack((cx + k * v[:, 0], cy - k * v[:, 1]))
        return screen, depth

    def pixels_per_metre(self, point) -> float:
        """Local scale [px/m] at a world point (the same everywhere for orthographic)."""
        if self.projection is Projection.ORTHOGRAPHIC:
            return self.scale
        v = self.view_coords(point)[0]
        return self.scale * self.distance / max(self.distance - v[2], _MIN_DEPTH)

    def pixels_per_metres(self, points) -> np.ndarray:
        """Local scale [px/m] at each of several world points, shape (N,)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.projection is Projection.ORTHOGRAPHIC:
            return np.full(len(p), self.scale)
        v = self.view_coords(p)
        return self.scale * self.distance / np.maximum(self.distance - v[:, 2], _MIN_DEPTH)

    def unproject(self, x: float, y: float, through) -> np.ndarray:
        """The world point [m] under pixel (x, y) in the view plane through ``through``.

        The view plane faces the camera; this is where a target placed at the cursor goes.
        """
        right, up, back = self.basis
        p0 = np.asarray(through, dtype=float)
        cx, cy = self.centre
        u, w = (x - cx) / self.scale, (cy - y) / self.scale
        target = np.asarray(self.target, dtype=float)
        if self.projection is Projection.ORTHOGRAPHIC:
            on_target_plane = target + u * right + w * up
            return on_target_plane + back * float(back @ (p0 - on_target_plane))
        eye = self.eye
        ray = target + u * right + w * up - eye
        t = float(back @ (p0 - eye)) / float(back @ ray)
        return eye + t * ray

    # -- navigation (each returns a new camera) -------------------------------------------

    def orbit(self, d_azimuth: float, d_elevation: float) -> Camera:
        """Turn about the target [rad]; elevation stays within ±90°."""
        elevation = min(max(self.elevation + d_elevation, -math.pi / 2), math.pi / 2)
        return replace(self, azimuth=self.azimuth + d_azimuth, elevation=elevation)

    def pan(self, dx: float, dy: float) -> Camera:
        """Move the view so the scene follows the mouse by (dx, dy) [px]."""
        right, up, _ = self.basis
        shift = (-dx * right + dy * up) / self.scale
        return replace(self, target=point3(np.asarray(self.target) + shift))

    def zoom(self, factor: float, about: tuple[float, float] | None = None) -> Camera:
        """Zoom by ``factor`` (>1 enlarges), keeping the world point under ``about`` [px] fixed."""
        if not (factor > 0 and math.isfinite(factor)):
            raise RoboposeError(f"zoom factor must be a positive number, got {factor!r}")
        zoomed = replace(self, scale=self.scale * factor)
        if about is None:
            return zoomed
        cx, cy = self.centre
        ax, ay = about
        # The pixel offset of the fixed point shrinks by the factor; pan it back.
        return zoomed.pan((ax - cx) * (1 - factor), (ay - cy) * (1 - factor))

    def with_view(self, preset: ViewPreset) -> Camera:
        azimuth, elevation = preset.angles
        return replace(self, azimuth=azimuth, elevation=elevation, projection=preset.projection)

    def resized(self, width: int, height: int) -> Camera:
        return replace(self, width=int(width), height=int(height))

    def fit(self, points, margin: float = 0.08, top: float = 0.0) -> Camera:
        """This camera centred and zoomed so every point [m] fits with ``margin`` (fraction) to
        spare, below the top ``top`` px of the view (which something is drawn over)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        if len(p) == 0:
            return self
        right, up, _ = self.basis
        rel = p - np.asarray(self.target, dtype=float)
        u, w = rel @ right, rel @ up
        span_u, span_w = float(np.ptp(u)), float(np.ptp(w))
        centre = (
            np.asarray(self.target, dtype=float)
            + right * (u.min() + span_u / 2)
            + up * (w.min() + span_w / 2)
        )
        top = min(max(float(top), 0.0), 0.5 * self.height)
        usable_w = self.width * (1 - 2 * margin)
        usable_h = (self.height - top) * (1 - 2 * margin)
        # A flat or single-point set still gets a finite zoom: at least 1 mm fills the view.
        scale = min(usable_w / max(span_u, 1e-3), usable_h / max(span_w, 1e-3))
        radius = float(np.max(np.linalg.norm(p - centre, axis=1)))
        distance = max(3.0 * radius, 0.05)
        fitted = replace(
            self, target=point3(centre), scale=scale, distance=distance
        )
        if self.projection is Projection.PERSPECTIVE:
            # Near points grow and shift: re-centre and re-zoom on the projected box a few times.
            for _ in range(6):
                screen = fitted.project(p)
                lo, hi = screen.min(axis=0), screen.max(axis=0)
                mid = (lo + hi) / 2
                cx, cy = fitted.centre
                fitted = fitted.pan(cx - mid[0], cy - mid[1])
                # Zoom about the centre so the farthest point from it lands on the margin.
                off = np.abs(fitted.project(p) - np.array([cx, cy])).max(axis=0)
                over = max(2 * off[0] / usable_w, 2 * off[1] / usable_h, 1e-9)
                fitted = replace(fitted, scale=fitted.scale / over)
        # The picture's middle moves to the middle of what is left under the top strip.
        return fitted.pan(0.0, top / 2) if top else fitted


def plane_normal(axes: np.ndarray, tol: float = 1e-6) -> np.ndarray | None:
    """The common direction of joint axes (world, shape (N, 3)) when all are parallel, else None.

    The sign is chosen so the normal points toward +z (then −y, then +x) for a stable view.
    """
    a = np.asarray(axes, dtype=float).reshape(-1, 3)
    if len(a) == 0:
        return None
    n = a[0] / np.linalg.norm(a[0])
    if not np.all(np.linalg.norm(np.cross(a, n), axis=1) <= tol * np.linalg.norm(a, axis=1)):
        return None
    for i, preferred in ((2, 1.0), (1, -1.0), (0, 1.0)):
        if abs(n[i]) > tol:
            return n if n[i] * preferred > 0 else -n
    return n


def camera_along(normal, **fields) -> Camera:
    """A camera looking along ``normal`` (a world direction toward the eye), e.g. a planar arm's."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    elevation = math.asin(max(-1.0, min(1.0, float(n[2]))))
    horizontal = math.hypot(float(n[0]), float(n[1]))
    azimuth = math.atan2(float(n[0]), float(-n[1])) if horizontal > 1e-9 else 0.0
    return Camera(azimuth=azimuth, elevation=elevation, **fields)
