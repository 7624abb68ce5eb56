"""Targets on the OpenMANIPULATOR-X through the editor's real loop: a double-click gives the
target to the effector drawn nearest the cursor on screen, and E / Shift+E give the selected
target to the next / previous effector, where it is, with the solver following."""

import numpy as np
import pygame
import pytest

from robopose.config import load_arm
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.state import Layout, initial_state
from tests.helpers import CONFIGS

from .loop_support import drive as loop_drive


def double_click(pos):
    for kind in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP) * 2:
        pygame.event.post(pygame.event.Event(kind, pos=pos, button=1))


def key(k, mod=0, text=""):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))


def drive(state, frames):
    seen, result = loop_drive(state, frames, step=0.01)
    return seen, result.state


@pytest.fixture
def omx():
    return initial_state(load_arm(CONFIGS / "openmanipulator_x.yaml"), layout=Layout(1280, 800))


def screen_of_effectors(state):
    geo = arm_geometry(state.tree, state.doc.pose)
    return dict(zip(state.tree.effector_names, state.camera.project(geo.effectors)))


@pytest.mark.parametrize("dx, dy", [(40, 0), (0, -40), (-30, 30), (25, 25)])
def test_a_double_click_picks_the_effector_nearest_on_screen(omx, dx, dy):
    px = screen_of_effectors(omx)
    x, y = px["end_effector"][0] + dx, px["end_effector"][1] + dy
    _, out = drive(omx, [lambda: double_click((int(x), int(y)))])
    nearest = min(px, key=lambda n: np.hypot(px[n][0] - int(x), px[n][1] - int(y)))
    assert [t.effector for t in out.doc.targets] == [nearest]
    assert out.selected_target == nearest


def test_e_gives_the_selected_target_to_the_next_effector_and_back(omx):
    px = screen_of_effectors(omx)
    gx, gy = (int(v) for v in px["gripper"])
    click = (gx, gy - 30)  # nearer the gripper's point than the arm tip's
    seen, out = drive(omx, [
        lambda: double_click(click),
        lambda: key(pygame.K_e, text="e"),
        None,
        lambda: key(pygame.K_e, pygame.KMOD_SHIFT, "E"),
    ])
    placed = seen[1].doc.targets
    assert [t.effector for t in placed] == ["gripper"]
    assert "E: give it to another effector" in seen[1].message
    names = omx.tree.effector_names
    after = names[(names.index("gripper") + 1) % len(names)]  # the next one, in tree order
    moved = seen[2]
    assert [t.effector for t in moved.doc.targets] == [after]
    assert moved.doc.targets[0].position == placed[0].position  # where it was
    assert moved.selected_target == after and f"now for {after}" in moved.message
    tip = arm_geometry(moved.tree, moved.doc.pose).effectors[names.index(after)]
    residual = dict(moved.solver.errors)[after]
    assert residual == pytest.approx(np.linalg.norm(tip - placed[0].position), abs=1e-9)
    assert len(moved.history.undo) == 2  # the new target, then the move to another effector
    assert [t.effector for t in out.doc.targets] == ["gripper"]  # Shift+E: back


def test_e_reaches_the_arm_tip_and_skips_effectors_that_have_targets(omx):
    names = omx.tree.effector_names
    px = screen_of_effectors(omx)
    gx, gy = (int(v) for v in px["gripper"])
    tx, ty = (int(v) for v in px["end_effector"])
    presses = [lambda: key(pygame.K_e, text="e") for _ in range(len(names))]
    seen, _ = drive(omx, [lambda: double_click((tx + 30, ty + 30)), None,
                          lambda: double_click((gx, gy - 30)), *presses])
    assert {t.effector for t in seen[3].doc.targets} == {"end_effector", "gripper"}
    owners = [tuple(sorted(t.effector for t in s.doc.targets)) for s in seen[4:]]
    assert all("end_effector" in o and len(o) == 2 for o in owners)  # never taken from it
    visited = {s.selected_target for s in seen[3:]}
    assert visited == set(names) - {"end_effector"}  # every free effector, in turn


def test_e_without_a_selected_target_says_what_to_do(omx):
    _, out = drive(omx, [lambda: key(pygame.K_e, text="e")])
    assert "select a target first" in out.message and not out.doc.targets
