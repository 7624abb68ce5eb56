"""Picking joints, targets and effectors in screen space."""

import numpy as np

from robopose.ui.geometry import arm_geometry
from robopose.ui.picking import PICK_RADIUS, joint_at, nearest_effector, target_at
from robopose.ui.state import Target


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
