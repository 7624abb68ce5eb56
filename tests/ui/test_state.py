"""Editor state types: documents, history, layout, dirty and unreachable flags."""

from dataclasses import replace

import pytest

from robopose.ui.document import HISTORY_LIMIT, History, Target
from robopose.ui.state import PANEL_WIDTH, STATUS_HEIGHT, TIMELINE_HEIGHT, Layout, SolverStatus, angle_wrap


def test_document_targets_one_per_effector(planar_state):
    doc = planar_state.doc.with_target(Target("tip", (0.1, 0, 0)))
    doc = doc.with_target(Target("tip", (0.2, 0, 0), 2.0))
    assert len(doc.targets) == 1 and doc.target("tip").weight == 2.0
    assert doc.target_points == {"tip": (0.2, 0, 0)} and doc.target_weights == {"tip": 2.0}
    assert doc.without_target("tip").targets == ()


def test_history_is_bounded(planar_state):
    h = History()
    for _ in range(HISTORY_LIMIT + 5):
        h = h.push(planar_state.doc)
    assert len(h.undo) == HISTORY_LIMIT


def test_layout_viewport():
    layout = Layout(1280, 800)
    assert layout.viewport == (0, 0, 1280 - PANEL_WIDTH, 800 - STATUS_HEIGHT - TIMELINE_HEIGHT)
    assert layout.strip == (0, 800 - STATUS_HEIGHT - TIMELINE_HEIGHT, 1280 - PANEL_WIDTH,
                            TIMELINE_HEIGHT)
    assert layout.in_viewport(10, 10) and not layout.in_viewport(1275, 10)
    assert not layout.in_viewport(10, 795) and not layout.in_viewport(10, 700)


def test_initial_state_opens_at_home_with_the_first_joint_selected(planar_state):
    assert planar_state.selected == "j1"
    assert planar_state.doc.pose == planar_state.tree.zero_pose()
    assert planar_state.camera.width == planar_state.layout.viewport[2]
    assert not planar_state.dirty


def test_unreachable_is_relative_to_reach(planar_state):
    s = replace(planar_state, solver=SolverStatus((("tip", 0.001), ("x", 0.01)), False, 3))
    assert s.unreachable == {"x"}  # reach 0.28 m: 1 % is 2.8 mm


def test_angle_wrap():
    assert angle_wrap(3 * 3.14159265) == pytest.approx(3.14159265, abs=1e-6)
    assert angle_wrap(-0.5) == pytest.approx(-0.5)
