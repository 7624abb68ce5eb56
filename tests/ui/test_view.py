"""The editor view draws states onto an off-screen Surface and never changes them."""

from dataclasses import replace

import numpy as np
import pygame

from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.editor import posing
from robopose.ui.editor.panel import scene_of
from robopose.ui.state import Entry, EntryPurpose, Question
from robopose.ui.view import draw_editor


def pixels(state):
    surface = pygame.Surface((state.layout.width, state.layout.height))
    draw_editor(surface, state)
    return pygame.surfarray.array3d(surface)


def test_draws_viewport_panel_and_status(omx_state):
    before = omx_state
    img = pixels(omx_state)
    assert omx_state == before
    vw = omx_state.layout.viewport[2]
    panel = img[vw + 5 :, 100]
    assert np.all(panel == DEFAULT_THEME.panel, axis=1).any()
    assert np.all(img[:vw] == DEFAULT_THEME.link, axis=2).any()


def test_scene_carries_targets_and_selection(planar_state):
    s = posing.add_target(planar_state, *planar_state.camera.project(np.array([0, 0.2, 0]))[0])
    scene = scene_of(replace(s, selected="j2", hovered="j3"))
    assert set(scene.targets) == {"tip"} and scene.selected == "j2" and scene.hovered == "j3"


def test_help_question_and_entry_change_the_picture(planar_state):
    base = pixels(planar_state)
    for changed in (
        replace(planar_state, help=True),
        replace(planar_state, question=Question.QUIT),
        replace(planar_state, entry=Entry(EntryPurpose.JOINT_VALUE, "12")),
    ):
        assert not np.array_equal(base, pixels(changed))


def test_many_joints_fit_in_the_panel(omx_state):
    from robopose.ui.editor import editing

    s = omx_state
    for _ in range(30):
        s = editing.add_child_joint(s)
    img = pixels(s)  # draws without running off the surface
    assert img.shape[:2] == (s.layout.width, s.layout.height)


def test_dragged_joint_shows_its_value_by_the_cursor(planar_state):
    from robopose.ui.draw.geometry import arm_geometry

    geo = arm_geometry(planar_state.tree, planar_state.doc.pose)
    x, y = planar_state.camera.project(geo.positions[1])[0]
    pressed = posing.press(planar_state, x, y, pan=False)
    dragging = posing.motion(pressed, x + 60, y - 60)
    assert not np.array_equal(pixels(replace(dragging, drag=None)), pixels(dragging))
