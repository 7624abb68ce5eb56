"""Dragging a follower (mimic) joint in the editor's real loop moves its leader: the follower
turns (or slides) as far as the mouse says, the leader by what the rule asks, and every other
follower of the leader with it."""

import math
from dataclasses import replace
from functools import partial

import numpy as np
import pygame
import pytest

from robopose.model import Arm, Effector, Joint, JointKind, JointTree, Mimic
from robopose.ui.app import run
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.state import Layout, initial_state

from .loop_support import FakeClock  # FakeClock(0.5): no two presses make a double-click


def mouse(kind, pos, **fields):
    pygame.event.post(pygame.event.Event(kind, pos=pos, **fields))


def drag(state, start, path):
    """Press at ``start``, move through ``path``, release: one step per frame."""
    frames = [partial(mouse, pygame.MOUSEBUTTONDOWN, start, button=1)]
    last = start
    for point in path:
        rel = (point[0] - last[0], point[1] - last[1])
        frames.append(partial(mouse, pygame.MOUSEMOTION, point, rel=rel, buttons=(1, 0, 0)))
        last = point
    frames.append(partial(mouse, pygame.MOUSEBUTTONUP, last, button=1))
    seen = []

    def script(frame, s):
        seen.append(s)
        if frame < len(frames):
            frames[frame]()

    result = run(state, max_frames=len(frames) + 1, clock=FakeClock(0.5), fps=None,
                 before_frame=script)
    return seen, result.state


def planar_with_follower(multiplier=0.5):
    """j3 follows j2 (downstream of it, so j3's centre moves as j2 turns)."""
    joints = [
        Joint("j1", None, JointKind.REVOLUTE, (0, 0, 1), (0, 0, 0), lower=-2.5, upper=2.5),
        Joint("j2", "j1", JointKind.REVOLUTE, (0, 0, 1), (0.1, 0, 0), lower=-2.5, upper=2.5),
        Joint("j3", "j2", JointKind.REVOLUTE, (0, 0, 1), (0.1, 0, 0), lower=-2.5, upper=2.5,
              mimic=Mimic("j2", multiplier)),
    ]
    tree = JointTree(joints, [Effector("tip", "j3", (0.08, 0, 0))])
    return initial_state(Arm("mimic", tree), layout=Layout(1280, 800))


@pytest.mark.parametrize("multiplier", [0.5, -1.0, 2.0])
def test_turning_a_revolute_follower_like_a_knob_moves_its_leader(multiplier):
    state = planar_with_follower(multiplier)
    geo = arm_geometry(state.tree, state.doc.pose)
    cx, cy = state.camera.project(geo.positions[2])[0]
    radius = 45.0
    turn = math.radians(30)
    path = [(cx + radius * math.cos(a), cy - radius * math.sin(a))  # counter-clockwise
            for a in np.linspace(0, turn, 7)]  # the first motion sets the knob's anchor
    seen, out = drag(state, (cx + radius, cy), path)
    assert seen[1].drag is not None and seen[1].drag.name == "j3"
    assert "j3 follows j2" in seen[1].message
    pose = out.doc.pose
    assert pose["j3"] == pytest.approx(turn, abs=0.02)  # as far as the mouse turned
    assert pose["j2"] == pytest.approx(turn / multiplier, abs=0.03)
    assert pose["j3"] == pytest.approx(multiplier * pose["j2"], abs=1e-9)
    assert pose["j1"] == 0.0
    assert len(out.history.undo) == 1  # one undo step for the drag


def test_sliding_one_finger_opens_the_gripper_and_moves_the_other():
    joints = [
        Joint("wrist", None, JointKind.REVOLUTE, (0, 0, 1), (0, 0, 0), lower=-2, upper=2),
        Joint("left", "wrist", JointKind.PRISMATIC, (0, 1, 0), (0.1, 0.01, 0), lower=0.0,
              upper=0.03),
        Joint("right", "wrist", JointKind.PRISMATIC, (0, -1, 0), (0.1, -0.01, 0), lower=0.0,
              upper=0.03, mimic=Mimic("left", 1.0)),
    ]
    tree = JointTree(joints, [Effector("grip", "wrist", (0.12, 0, 0))])
    state = initial_state(Arm("gripper", tree), layout=Layout(1280, 800))
    geo = arm_geometry(state.tree, state.doc.pose)
    start, ahead = state.camera.project(np.array([geo.mounts[2], geo.mounts[2] + geo.axes[2]]))
    along = (ahead - start) / np.linalg.norm(ahead - start)
    px_per_m = np.linalg.norm(ahead - start)
    grab = start + along * 0.0  # the right finger's joint
    path = [tuple(grab + along * px_per_m * d) for d in (0.005, 0.01, 0.015)]
    _, out = drag(state, tuple(grab), path)
    pose = out.doc.pose
    assert pose["right"] == pytest.approx(0.015, abs=1e-3)
    assert pose["left"] == pytest.approx(pose["right"], abs=1e-12)  # the leader moved


def test_removing_a_leader_takes_its_followers_along():
    """Ctrl+Delete on the OpenMANIPULATOR-X's gripper, answered yes: its mimic finger goes too
    (it would mimic a joint that is gone), and the arm stays editable."""
    from robopose.config import load_arm
    from tests.helpers import CONFIGS

    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    followers = [n for n in arm.tree.followers if arm.tree.leader_of(n) == "gripper"]
    state = initial_state(arm, layout=Layout(1280, 800))
    state = replace(state, selected="gripper")

    def key(k, mod=0, text=""):
        pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))

    frames = [lambda: key(pygame.K_DELETE, pygame.KMOD_CTRL), lambda: key(pygame.K_y, text="y")]

    def script(frame, s):
        if frame < len(frames):
            frames[frame]()

    out = run(state, max_frames=3, clock=FakeClock(0.5), fps=None, before_frame=script).state
    assert "gripper" not in out.tree
    for name in followers:
        assert name not in out.tree
    assert all(n in out.tree for n in ("joint1", "joint2", "joint3", "joint4"))
    assert f"removed gripper{''.join(', ' + n for n in followers)}" in out.message
