"""Picking joints, targets and effectors in screen space."""

import numpy as np

from robopose.ui.document import Target
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.editor.picking import (
    PICK_RADIUS,
    joint_at,
    link_joint_at,
    nearest_effector,
    target_at,
)


def test_joint_at_and_miss(planar_state):
    s = planar_state
    geo = arm_geometry(s.tree, s.doc.pose)
    x, y = s.camera.project(geo.positions[1])[0]
    assert joint_at(s.camera, geo, x + 5, y - 5) == "j2"
    assert joint_at(s.camera, geo, x + PICK_RADIUS + 20, y + 300) is None


def test_target_at(planar_state):
    doc = planar_state.doc.with_target(Target("tip", (0.1, 0.1, 0.0)))
    x, y = planar_state.camera.project(np.array([0.1, 0.1, 0.0]))[0]
    assert target_at(planar_state.camera, doc, x + 3, y) == "tip"
    assert target_at(planar_state.camera, doc, x + 40, y) is None
    assert target_at(planar_state.camera, planar_state.doc, x, y) is None


def test_nearest_effector_at_any_distance(figure_state):
    s = figure_state
    geo = arm_geometry(s.tree, s.doc.pose)
    left = s.camera.project(geo.effectors[s.tree.effector_index("l_hand")])[0]
    assert nearest_effector(s.camera, geo, left[0] - 500, left[1]) in {"l_hand", "r_hand"}
    assert nearest_effector(s.camera, geo, *left) == "l_hand"


def test_link_under_the_cursor_names_the_joint_it_hangs_from(planar_state):
    s = planar_state  # zero pose: j1 at 0, j2 at 0.1 m, j3 at 0.2 m, tip at 0.28 m along x
    geo = arm_geometry(s.tree, s.doc.pose)
    on = lambda x_m: s.camera.project(np.array([x_m, 0.0, 0.0]))[0]  # noqa: E731
    assert link_joint_at(s.camera, geo, *on(0.05)) == "j1"
    assert link_joint_at(s.camera, geo, *on(0.15)) == "j2"
    assert link_joint_at(s.camera, geo, *on(0.25)) == "j3"  # the effector's link
    x, y = on(0.15)
    assert link_joint_at(s.camera, geo, x, y + 40) is None
