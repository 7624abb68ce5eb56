"""Side panel and status bar texts."""

import math

import numpy as np
import pygame

from robopose.model import JointKind
from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.editor import posing
from robopose.ui.editor import view as panel


def test_value_and_limit_texts():
    assert panel._value_text(JointKind.REVOLUTE, math.pi / 2).strip() == "+90.0°"
    assert panel._value_text(JointKind.PRISMATIC, 0.0125).strip() == "+12.5 mm"
    assert panel._limits_text(JointKind.REVOLUTE, -math.inf, math.inf) == "continuous"
    assert panel._limits_text(JointKind.REVOLUTE, -math.pi, math.pi) == "[-180, 180]"


def test_joint_at_limit_is_red_in_the_panel(planar_state):
    s = posing.set_joint(planar_state, "j2", 2.5)
    surface = pygame.Surface((s.layout.width, s.layout.height))
    panel.draw_panel(surface, s, DEFAULT_THEME)
    img = pygame.surfarray.array3d(surface)
    assert np.all(img[s.layout.viewport[2] :] == DEFAULT_THEME.at_limit, axis=2).any()


def test_status_bar_shows_unreachable_targets(planar_state):
    s = posing.add_target(planar_state, *planar_state.camera.project(np.array([3.0, 0, 0]))[0])
    surface = pygame.Surface((s.layout.width, s.layout.height))
    panel.draw_status(surface, s, DEFAULT_THEME)
    blank = pygame.Surface((s.layout.width, s.layout.height))
    panel.draw_status(blank, planar_state, DEFAULT_THEME)
    assert not np.array_equal(pygame.surfarray.array3d(surface), pygame.surfarray.array3d(blank))
    assert s.unreachable == {"tip"}
