"""A target's direction in the editor, through its real loop: Q points the gripper down (Shift+Q
forward, Alt+Q as it points now, the same preset again frees it), the arrow's tip drags the
direction round a sphere about the target, and the solver follows."""

import math

import numpy as np
import pygame
import pytest

from robopose.config import load_arm
from robopose.ui.draw.aim import angle_residual, arrow_tip, effector_axis
from robopose.ui.state import Layout, initial_state
from tests.helpers import CONFIGS

from .loop_support import drive as loop_drive


def post(kind, **attrs):
    pygame.event.post(pygame.event.Event(kind, **attrs))


def double_click(pos):
    for kind in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP) * 2:
        post(kind, pos=pos, button=1)


def key(k, mod=0, text=""):
    post(pygame.KEYDOWN, key=k, mod=mod, unicode=text)


def drive(state, frames):
    """Run the loop; ``frames[k](s)`` posts frame ``k``'s events, ``s`` the state it begins with."""
    seen, result = loop_drive(state, frames, step=0.01, with_state=True)
    return seen, result.state


@pytest.fixture
def omx(tmp_path):
    """The bundled OpenMANIPULATOR-X with the gripper's approach axis (x of joint4) as its axis."""
    text = (CONFIGS / "openmanipulator_x.yaml").read_text()
    text = text.replace("{name: end_effector, joint: joint4, point: [0.126, 0, 0]}",
                        "{name: end_effector, joint: joint4, point: [0.126, 0, 0], axis: [1, 0, 0]}")
    path = tmp_path / "omx.yaml"
    path.write_text(text)
    (tmp_path / "openmanipulator_x.urdf").write_text((CONFIGS / "openmanipulator_x.urdf").read_text())
    return initial_state(load_arm(path), layout=Layout(1280, 800))


REACHABLE = np.array([0.2, 0.0, 0.05])  # [m] in front of the arm, low: the gripper can point down


def place(s):
    """A double-click on the screen point of :data:`REACHABLE` (in the front view)."""
    x, y = s.camera.project(REACHABLE)[0]
    double_click((int(x), int(y)))


def front(s):
    key(pygame.K_1, text="1")


def test_q_points_the_gripper_down_and_the_solve_reaches_it(omx):
    seen, out = drive(omx, [
        front, place,
        lambda s: key(pygame.K_q, text="q"),
        lambda s: key(pygame.K_SPACE, pygame.KMOD_SHIFT, " "),
        None,
    ])
    placed = seen[2].doc.target("end_effector")
    assert placed is not None
    np.testing.assert_allclose(placed.position, REACHABLE, atol=2e-3)
    target = seen[3].doc.target("end_effector")
    assert target is not None and target.direction == (0.0, 0.0, -1.0)
    assert "pointing down" in seen[3].message
    assert len(seen[3].history.undo) == 2  # the target, then its direction
    solved = out.doc.target("end_effector")
    assert out.solver.converged, out.solver
    _, axis = effector_axis(out.tree, out.doc.pose, "end_effector")
    assert axis @ np.array([0.0, 0.0, -1.0]) > math.cos(1e-3)
    assert angle_residual(out.tree, out.doc.pose, "end_effector", solved.direction) < 1e-3
    q = out.doc.pose.q
    assert np.all(q >= out.tree.lower) and np.all(q <= out.tree.upper)


def test_alt_q_keeps_the_current_direction_and_the_same_preset_again_frees_it(omx):
    seen, out = drive(omx, [
        front, place,
        lambda s: key(pygame.K_q, pygame.KMOD_ALT, "q"),
        lambda s: key(pygame.K_q, pygame.KMOD_SHIFT, "Q"),
        lambda s: key(pygame.K_q, pygame.KMOD_SHIFT, "Q"),
    ])
    kept = seen[3].doc.target("end_effector").direction
    _, axis = effector_axis(seen[2].tree, seen[2].doc.pose, "end_effector")
    np.testing.assert_allclose(kept, axis, atol=1e-9)
    assert seen[4].doc.target("end_effector").direction == (1.0, 0.0, 0.0)
    assert out.doc.target("end_effector").direction is None
    assert "any direction" in out.message


def test_dragging_the_arrow_tip_turns_the_direction_towards_the_cursor_as_one_undo_step(omx):
    at = {}

    def press(s):
        target = s.doc.target("end_effector")
        x, y = s.camera.project(arrow_tip(s.tree, target.position, target.direction))[0]
        at["tip"] = (int(x), int(y))
        post(pygame.MOUSEBUTTONDOWN, pos=at["tip"], button=1)

    def move(k):
        x, y = at["tip"]
        post(pygame.MOUSEMOTION, pos=(x + 10 * k, y), rel=(10, 0), buttons=(1, 0, 0))

    seen, out = drive(omx, [
        front, place, lambda s: key(pygame.K_q, text="q"), None, press,
        *(lambda s, k=k: move(k) for k in range(1, 5)),
        lambda s: post(pygame.MOUSEBUTTONUP, pos=(at["tip"][0] + 40, at["tip"][1]), button=1),
        lambda s: key(pygame.K_z, pygame.KMOD_CTRL, "z"),
    ])
    turned = seen[-2]  # after the release, before the undo
    target = turned.doc.target("end_effector")
    assert target.position == seen[3].doc.target("end_effector").position  # the point stays
    d = np.asarray(target.direction)
    assert np.linalg.norm(d) == pytest.approx(1.0)
    assert d @ np.array([0.0, 0.0, -1.0]) < math.cos(math.radians(5))  # it turned
    # past the sphere's outline the tip points at the cursor from the target, on the outline
    centre, tip = turned.camera.project(np.array([target.position, arrow_tip(turned.tree, target.position,
                                                                             target.direction)]))
    cursor = np.array([at["tip"][0] + 40, at["tip"][1]]) - centre
    arm = tip - centre
    turn = math.atan2(arm[0] * cursor[1] - arm[1] * cursor[0], arm @ cursor)
    assert abs(math.degrees(turn)) < 1.0
    assert abs(d @ turned.camera.back) < 1e-9
    assert len(turned.history.undo) == 3  # target, direction, the drag
    assert out.doc.target("end_effector").direction == (0.0, 0.0, -1.0)  # Ctrl+Z: back


def test_q_without_a_selected_target_says_what_to_do(omx):
    _, out = drive(omx, [lambda s: key(pygame.K_q, text="q")])
    assert "select a target first" in out.message and not out.doc.targets
