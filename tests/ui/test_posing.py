"""Posing on editor states: nudges, typed values, joint drags, targets and the solver."""

import math
from dataclasses import replace

import numpy as np
import pytest

from robopose.model import forward
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.editor import posing
from robopose.ui.state import DragKind


def screen_of_joint(state, name):
    geo = arm_geometry(state.tree, state.doc.pose)
    return state.camera.project(geo.positions[state.tree.index(name)])[0]


def test_nudge_small_and_large_steps_and_limits(planar_state):
    s = replace(planar_state, selected="j2")
    s = posing.nudge(s, 3, large=False)
    assert s.doc.pose["j2"] == pytest.approx(math.radians(3))
    s = posing.nudge(s, 1, large=True)
    assert s.doc.pose["j2"] == pytest.approx(math.radians(13))
    s = posing.nudge(s, 100, large=True)
    assert s.doc.pose["j2"] == pytest.approx(2.5)  # clipped at the upper limit
    assert len(s.history.undo) == 3


def test_nudge_prismatic_in_millimetres(omx_state):
    s = posing.nudge(replace(omx_state, selected="gripper"), 2, large=False)
    assert s.doc.pose["gripper"] == pytest.approx(0.002)


def test_nudge_without_selection_explains(planar_state):
    s = posing.nudge(replace(planar_state, selected=None), 1, False)
    assert "select a joint" in s.message and s.doc == planar_state.doc


def test_select_joint_cycles_movable_joints(planar_state):
    s = replace(planar_state, selected="j3")
    assert posing.select_joint(s, 1).selected == "j1"
    assert posing.select_joint(s, -1).selected == "j2"
    assert posing.select_joint(replace(s, selected=None), -1).selected == "j3"


def test_dragging_a_joint_like_a_knob_turns_it_and_is_one_undo_step(planar_state):
    s = planar_state  # top view: the z axes point at the viewer
    cx, cy = screen_of_joint(s, "j2")
    s = posing.press(s, cx, cy, pan=False)
    assert s.drag.kind is DragKind.JOINT and s.selected == "j2"
    r = 60.0
    for deg in range(0, 91, 10):  # a quarter turn counter-clockwise on the screen
        a = math.radians(deg)
        s = posing.motion(s, cx + r * math.cos(a), cy - r * math.sin(a))
    assert s.doc.pose["j2"] == pytest.approx(math.pi / 2, abs=1e-6)
    s = posing.release(s)
    assert s.drag is None and len(s.history.undo) == 1
    assert s.history.undo[0].pose == planar_state.doc.pose


def test_drag_on_edge_on_axis_uses_sideways_motion(omx_state):
    from robopose.ui.draw.camera import ViewPreset

    s = replace(omx_state, camera=omx_state.camera.with_view(ViewPreset.FRONT))
    x, y = screen_of_joint(s, "joint1")  # a vertical axis seen from the front
    s = posing.press(s, x, y, pan=False)
    s = posing.motion(s, x + 50, y)
    assert s.doc.pose["joint1"] == pytest.approx(50 * posing.DRAG_RAD_PER_PX)


def test_dragging_a_prismatic_joint_slides_it_along_its_axis(omx_state):
    from robopose.ui.draw.camera import ViewPreset

    s = replace(omx_state, camera=omx_state.camera.with_view(ViewPreset.TOP))
    s = replace(s, doc=replace(s.doc, pose=s.tree.zero_pose()))
    x, y = screen_of_joint(s, "gripper")
    s = posing.press(s, x, y, pan=False)
    assert s.selected == "gripper"
    px_per_m = s.camera.scale
    s = posing.motion(s, x, y - 0.005 * px_per_m)  # the gripper axis is +y: up on the screen
    assert s.doc.pose["gripper"] == pytest.approx(0.005, abs=1e-9)


def test_cancelled_drag_restores_the_pose(planar_state):
    cx, cy = screen_of_joint(planar_state, "j3")
    s = posing.press(planar_state, cx, cy + 40, pan=False)  # misses the arm: orbit
    assert s.drag.kind is DragKind.ORBIT
    s = posing.press(planar_state, cx, cy, pan=False)
    s = posing.motion(s, cx + 40, cy)
    s = posing.motion(s, cx, cy - 40)
    assert s.doc.pose != planar_state.doc.pose
    assert posing.cancel_drag(s).doc == planar_state.doc


def test_add_target_places_it_in_the_view_plane_and_solves(planar_state):
    s = planar_state
    tip = forward(s.tree, s.doc.pose)["tip"]
    x, y = s.camera.project(tip + np.array([-0.05, 0.08, 0]))[0]
    s = posing.add_target(s, x, y)
    target = s.doc.target("tip")
    assert target is not None and target.position[2] == pytest.approx(0.0)
    np.testing.assert_allclose(target.position[:2], (tip + np.array([-0.05, 0.08, 0]))[:2], atol=1e-9)
    reached = forward(s.tree, s.doc.pose)["tip"]
    assert np.linalg.norm(reached - np.array(target.position)) < 1e-4
    assert s.unreachable == frozenset() and len(s.history.undo) == 1


def test_dragging_a_target_makes_the_solver_follow(planar_state):
    s = planar_state
    tip = forward(s.tree, s.doc.pose)["tip"]
    x, y = s.camera.project(tip)[0]
    s = posing.add_target(s, x - 20, y - 20)
    tx, ty = s.camera.project(np.array(s.doc.target("tip").position))[0]
    s = posing.press(s, tx, ty, pan=False)
    assert s.drag.kind is DragKind.TARGET
    for k in range(1, 11):
        s = posing.motion(s, tx - 6 * k, ty - 8 * k)
        reached = forward(s.tree, s.doc.pose)["tip"]
        assert np.linalg.norm(reached - np.array(s.doc.target("tip").position)) < 1e-3
    undo_before = len(s.history.undo)
    s = posing.release(s)
    assert len(s.history.undo) == undo_before + 1


def test_unreachable_target_is_reported(planar_state):
    s = planar_state
    x, y = s.camera.project(np.array([2.0, 0.0, 0.0]))[0]  # the arm reaches 0.28 m
    s = posing.add_target(s, x, y)
    assert s.unreachable == {"tip"}
    assert dict(s.solver.errors)["tip"] > 1.0


def test_step_and_full_solve(planar_state):
    s = posing.add_target(planar_state, *planar_state.camera.project(np.array([0.0, 0.2, 0]))[0])
    far = replace(s, doc=replace(s.doc, pose=s.tree.zero_pose()))
    stepped = posing.solve_step(far)
    err = lambda st: np.linalg.norm(forward(st.tree, st.doc.pose)["tip"] - [0, 0.2, 0])  # noqa: E731
    assert err(stepped) < err(far)
    assert stepped.solver.iterations == 1
    solved = posing.solve_full(far)
    assert err(solved) < 1e-5 and solved.solver.converged


def test_solver_commands_without_targets_explain(planar_state):
    assert "no targets" in posing.solve_step(planar_state).message
    assert "no targets" in posing.solve_full(planar_state).message


def test_weights_scale_and_typed(planar_state):
    s = posing.add_target(planar_state, *planar_state.camera.project(np.array([0, 0.2, 0]))[0])
    s = posing.scale_weight(s, 2.0)
    assert s.doc.target("tip").weight == 2.0
    s = posing.set_weight(s, 0.25)
    assert s.doc.target("tip").weight == 0.25
    assert "positive" in posing.set_weight(s, -1).message


def test_remove_target(planar_state):
    s = posing.add_target(planar_state, *planar_state.camera.project(np.array([0, 0.2, 0]))[0])
    s = posing.remove_target(s, "tip")
    assert s.doc.targets == () and s.selected_target is None
    assert "no target" in posing.remove_target(s, "tip").message


def test_hover_follows_the_cursor(planar_state):
    x, y = screen_of_joint(planar_state, "j2")
    assert posing.motion(planar_state, x + 3, y).hovered == "j2"
    assert posing.motion(planar_state, x + 200, y + 200).hovered is None


def test_grabbing_a_link_swings_the_joint_it_hangs_from(planar_state):
    s = planar_state
    on = lambda x_m, y_m: s.camera.project(np.array([x_m, y_m, 0.0]))[0]  # noqa: E731
    s = posing.press(s, *on(0.17, 0.0), pan=False)  # on the link from j2 to j3
    assert s.drag.kind is DragKind.JOINT and s.drag.name == "j2"
    for deg in range(0, 31, 5):  # swing it 30° about j2 at (0.1, 0)
        a = math.radians(deg)
        s = posing.motion(s, *on(0.1 + 0.07 * math.cos(a), 0.07 * math.sin(a)))
    assert s.doc.pose["j2"] == pytest.approx(math.radians(30), abs=1e-6)
