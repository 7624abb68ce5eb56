"""Opening an animation through the editor's real loop (Ctrl+O, a typed path) frames the camera
on the whole motion: the branching figure's hands stay on screen all through its dance."""

import argparse
from dataclasses import replace

import numpy as np
import pygame

from robopose.cli.edit_panels import with_panels
from robopose.config import load_arm
from robopose.ui.app import run
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.state import Layout, initial_state
from tests.helpers import CONFIGS, ROOT

from .loop_support import FakeClock, key

DANCE = ROOT / "examples" / "branching_dance.yaml"


def clear_and_type(text):
    for _ in range(200):
        key(pygame.K_BACKSPACE)
    pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))
    key(pygame.K_RETURN)


def on_screen(state, poses):
    """Whether every effector and joint at ``poses`` projects inside the viewport."""
    _, _, w, h = state.layout.viewport
    for pose in poses:
        geo = arm_geometry(state.tree, pose)
        points = state.camera.project(np.vstack([geo.positions, geo.effectors]))
        if not (np.all(points[:, 0] >= 0) and np.all(points[:, 0] < w)
                and np.all(points[:, 1] >= 0) and np.all(points[:, 1] < h)):
            return False
    return True


def test_ctrl_o_frames_the_whole_animation(tmp_path):
    arm = load_arm(CONFIGS / "planar_branching.yaml")
    args = argparse.Namespace(animation=None, port=None, connect=False, live=False, play=False)
    start = initial_state(arm, tmp_path / "arm.yaml", Layout(1280, 800))
    start = replace(start, camera=start.camera.zoom(2.5))  # a close-up
    state, runner = with_panels(start, arm, args)
    seen = []
    frames = [lambda: key(pygame.K_o, "o", pygame.KMOD_CTRL), lambda: clear_and_type(str(DANCE))]

    def script(frame, s):
        seen.append(s)
        if frame < len(frames):
            frames[frame]()

    result = run(state, max_frames=4, clock=FakeClock(), fps=None, before_frame=script,
                 runner=runner)
    out = result.state
    assert out.timeline.path == DANCE
    motion = out.timeline.timeline
    poses = [motion.sample(motion.duration * k / 40).clip(out.tree) for k in range(41)]
    assert not on_screen(seen[1], poses)  # the close-up did not show the dance
    assert on_screen(out, poses)
