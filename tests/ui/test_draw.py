"""Drawing a scene onto an off-screen Surface: it draws, it is deterministic, options matter."""

import numpy as np
import pygame
import pytest

from robopose.model import forward
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.draw.geometry import Scene, default_camera, reach_points
from robopose.ui.draw.scene import draw_scene
from robopose.ui.draw.style import DEFAULT_THEME, DrawOptions


def render(tree, scene, view=None, options=None, size=(320, 240)):
    options = options or DrawOptions()
    surface = pygame.Surface(size)
    targets = [np.reshape(t, (1, 3)) for t in scene.targets.values()]
    points = [reach_points(tree, [scene.pose]), *targets]
    camera = default_camera(tree, *size, view).fit(np.vstack(points))
    draw_scene(surface, camera, scene, options=options)
    return pygame.surfarray.array3d(surface), camera


@pytest.mark.parametrize("view", [None, *ViewPreset])
def test_draws_the_arm_in_link_colour(omx, view):
    pixels, _ = render(omx, Scene(omx, omx.pose(joint2=-0.4, joint3=0.5)), view)
    link = np.all(pixels == DEFAULT_THEME.link, axis=2)
    assert link.sum() > 100


def test_drawing_is_deterministic_and_pose_dependent(omx):
    a, _ = render(omx, Scene(omx, omx.pose(joint2=0.2)))
    b, _ = render(omx, Scene(omx, omx.pose(joint2=0.2)))
    c, _ = render(omx, Scene(omx, omx.pose(joint2=0.5)))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_target_and_residual_are_drawn_at_the_target(planar):
    pose = planar.pose(j2=0.5)
    tip = forward(planar, pose)["tip"]
    scene = Scene(planar, pose, targets={"tip": tuple(tip + np.array([0.05, 0.05, 0]))})
    pixels, camera = render(planar, scene, options=DrawOptions(labels=False))
    x, y = camera.project(np.array(scene.targets["tip"]))[0]
    window = pixels[int(x) - 14 : int(x) + 15, int(y) - 14 : int(y) + 15]
    assert np.all(window == DEFAULT_THEME.target, axis=2).any()
    unreachable = Scene(planar, pose, targets=scene.targets, unreachable=frozenset({"tip"}))
    pixels, _ = render(planar, unreachable, options=DrawOptions(labels=False))
    window = pixels[int(x) - 14 : int(x) + 15, int(y) - 14 : int(y) + 15]
    assert np.all(window == DEFAULT_THEME.unreachable, axis=2).any()


def test_joint_at_limit_is_highlighted(planar):
    free, _ = render(planar, Scene(planar, planar.pose(j2=0.3)))
    stuck, _ = render(planar, Scene(planar, planar.pose(j2=2.5)))
    colour = DEFAULT_THEME.at_limit
    assert not np.all(free == colour, axis=2).any()
    assert np.all(stuck == colour, axis=2).any()


def test_ghosts_labels_and_grid_change_the_picture(planar):
    pose = planar.pose(j2=0.3)
    plain = DrawOptions(labels=False, grid=False)
    base, _ = render(planar, Scene(planar, pose), options=plain)
    ghost, _ = render(planar, Scene(planar, pose, ghosts=(planar.pose(j1=1.0),)), options=plain)
    labelled, _ = render(planar, Scene(planar, pose), options=DrawOptions(grid=False))
    gridded, _ = render(planar, Scene(planar, pose), options=DrawOptions(labels=False))
    for other in (ghost, labelled, gridded):
        assert not np.array_equal(base, other)


def test_without_antialiasing_only_palette_colours_appear(planar):
    opts = DrawOptions(antialias=False, labels=False, grid=False, limits=False)
    pixels, _ = render(planar, Scene(planar, planar.pose(j2=0.3)), options=opts)
    colours = {tuple(c) for c in pixels.reshape(-1, 3)}
    assert DEFAULT_THEME.background in colours and DEFAULT_THEME.link in colours
    assert len(colours) < 12
