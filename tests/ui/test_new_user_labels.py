"""Joint and effector names in the viewport do not cover each other: laid out for the branching
figure (where 'spine' and the shoulders meet) and the OpenMANIPULATOR-X as the editor's real
loop shows them at 1280x800, at rest and all through the figure's dance."""

import argparse
import itertools

import numpy as np
import pygame
import pytest

from robopose.cli.edit_panels import with_panels
from robopose.config import load_arm
from robopose.ui.app import run
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.draw.scene import label_layout
from robopose.ui.editor.panel import VIEW_OPTIONS, scene_of
from robopose.ui.state import Layout, initial_state
from tests.helpers import CONFIGS, ROOT

from .loop_support import FakeClock


def overlapping(state):
    """The pairs of labels that cover each other in ``state``'s viewport."""
    scene = scene_of(state)
    geo = arm_geometry(state.tree, state.doc.pose)
    joint_px = state.camera.project(geo.positions)
    eff_px = state.camera.project(geo.effectors)
    _, _, w, h = state.layout.viewport
    unit = VIEW_OPTIONS.unit_for(w, h)
    placed = label_layout(scene, joint_px, eff_px, unit, pygame.Rect(0, 0, w, h))
    assert {name for name, _, _ in placed} >= set(state.tree.names)
    return [(a[0], b[0]) for a, b in itertools.combinations(placed, 2) if a[1].colliderect(b[1])]


def opened(config, animation=None):
    arm = load_arm(CONFIGS / config)
    args = argparse.Namespace(animation=animation, port=None, connect=False, live=False,
                              play=animation is not None)
    return with_panels(initial_state(arm, layout=Layout(1280, 800)), arm, args)


@pytest.mark.parametrize("config", ["planar_branching.yaml", "openmanipulator_x.yaml"])
def test_no_label_covers_another_at_the_start(config):
    state, runner = opened(config)
    result = run(state, max_frames=2, clock=FakeClock(), fps=None, runner=runner)
    assert overlapping(result.state) == []


def test_no_label_covers_another_all_through_the_dance():
    state, runner = opened("planar_branching.yaml", ROOT / "examples" / "branching_dance.yaml")
    seen = []
    result = run(state, max_frames=90, clock=FakeClock(), fps=None, runner=runner,
                 before_frame=lambda frame, s: seen.append(s))
    assert result.state.timeline.playback.playing
    poses = {tuple(np.round(s.doc.pose.q, 6)) for s in seen}
    assert len(poses) > 30  # it played
    assert [(k, overlapping(s)) for k, s in enumerate(seen) if overlapping(s)] == []
