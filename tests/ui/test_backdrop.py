"""The backdrop: grid step and plane, and the cache that draws it once per camera."""

import pygame
import pytest

from robopose.ui.draw.backdrop import backdrop, grid_plane, nice_step
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.draw.geometry import default_camera
from robopose.ui.draw.style import DEFAULT_THEME


def test_nice_steps():
    assert nice_step(0.013) == pytest.approx(0.02)
    assert nice_step(0.05) == pytest.approx(0.05)
    assert nice_step(0.051) == pytest.approx(0.1)
    assert nice_step(3.0) == pytest.approx(5.0)


def test_grid_plane_faces_the_camera(omx):
    assert grid_plane(default_camera(omx, 10, 10, ViewPreset.FRONT)) == 1
    assert grid_plane(default_camera(omx, 10, 10, ViewPreset.SIDE)) == 0
    assert grid_plane(default_camera(omx, 10, 10, ViewPreset.TOP)) == 2
    assert grid_plane(default_camera(omx, 10, 10, ViewPreset.ISO)) == 2


def test_backdrop_is_cached_per_camera(omx):
    cam = default_camera(omx, 200, 100)
    a = backdrop((200, 100), cam, 0.4, DEFAULT_THEME, 1.0, True, True)
    assert backdrop((200, 100), cam, 0.4, DEFAULT_THEME, 1.0, True, True) is a
    other = backdrop((200, 100), cam.orbit(0.1, 0), 0.4, DEFAULT_THEME, 1.0, True, True)
    assert other is not a
    plain = backdrop((200, 100), cam, 0.4, DEFAULT_THEME, 1.0, True, False)
    assert isinstance(plain, pygame.Surface)
    assert pygame.surfarray.array3d(plain).tolist() != pygame.surfarray.array3d(a).tolist()
