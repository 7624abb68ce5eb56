"""Typed entries, the pose library and structure edits on editor states."""

import math
from dataclasses import replace

import pytest

from robopose.model import JointKind
from robopose.ui.editor import editing, posing
from robopose.ui.state import EntryPurpose, Question


def typed(state, purpose, text):
    s = editing.begin_entry(state, purpose)
    s = replace(s, entry=replace(s.entry, text=""))
    for ch in text:
        s = editing.entry_input(s, ch)
    return editing.entry_commit(s)


def test_display_units_round_trip():
    assert editing.display_value(JointKind.REVOLUTE, math.pi) == pytest.approx(180)
    assert editing.display_value(JointKind.PRISMATIC, 0.012) == pytest.approx(12)
    assert editing.internal_value(JointKind.PRISMATIC, 12) == pytest.approx(0.012)


def test_type_a_joint_value_in_degrees(planar_state):
    s = editing.begin_entry(replace(planar_state, selected="j2"), EntryPurpose.JOINT_VALUE)
    assert s.entry.text == "0"
    s = editing.entry_backspace(s)
    for ch in "45":
        s = editing.entry_input(s, ch)
    s = editing.entry_commit(s)
    assert s.entry is None and s.doc.pose["j2"] == pytest.approx(math.radians(45))


def test_bad_typed_value_is_a_message(planar_state):
    s = typed(replace(planar_state, selected="j2"), EntryPurpose.JOINT_VALUE, "fast")
    assert "expected numbers" in s.message and s.doc == planar_state.doc


def test_entry_needs_a_selection(planar_state):
    s = editing.begin_entry(replace(planar_state, selected=None), EntryPurpose.JOINT_VALUE)
    assert s.entry is None and "select a joint" in s.message


def test_pose_library_save_apply_rename_delete(figure_state):
    s = posing.set_joint(replace(figure_state, selected="waist"), "waist", 0.5)
    s = typed(s, EntryPurpose.POSE_NAME, "lean")
    assert [n for n, _ in s.library] == ["wave", "lean"] and s.library_index == 1
    assert s.dirty
    s = posing.set_joint(s, "waist", 0.0)
    s = editing.library_apply(s)
    assert s.doc.pose["waist"] == pytest.approx(0.5)
    s = typed(s, EntryPurpose.POSE_RENAME, "tilt")
    assert [n for n, _ in s.library] == ["wave", "tilt"]
    assert "exists" in typed(s, EntryPurpose.POSE_RENAME, "wave").message
    s = editing.library_select(s, 1)
    assert s.library_index == 0
    asked = editing.library_delete(s)
    assert asked.question is Question.DELETE_POSE
    s = editing.delete_pose(asked)
    assert [n for n, _ in s.library] == ["tilt"]


def test_pose_names_are_one_word(figure_state):
    assert "one word" in typed(figure_state, EntryPurpose.POSE_NAME, "my pose").message


def test_saving_an_existing_name_replaces_it_in_place(figure_state):
    s = posing.set_joint(figure_state, "waist", 0.3)
    s = editing.save_pose(s, "wave")
    assert [n for n, _ in s.library] == ["wave"]
    assert dict(s.library)["wave"]["waist"] == pytest.approx(0.3)


def test_mirror_pose(figure_state, planar_state):
    s = posing.set_joint(figure_state, "l_shoulder", 0.8)
    m = editing.mirror_pose(s)
    assert m.doc.pose["r_shoulder"] == pytest.approx(-0.8)
    assert m.doc.pose["l_shoulder"] == pytest.approx(0.0)
    assert "no mirror map" in editing.mirror_pose(planar_state).message


def test_add_child_remove_and_undo_structure(planar_state):
    s = editing.add_child_joint(replace(planar_state, selected="j2"))
    assert "j2_child" in s.tree and s.tree.joint("j2_child").parent == "j2"
    assert s.doc.pose.names == s.tree.names
    asked = editing.ask_remove_joint(replace(s, selected="j2"))
    assert asked.question is Question.REMOVE_JOINT
    removed = editing.remove_joint(asked)
    assert removed.tree.names == ("j1",)
    assert removed.doc.targets == ()
    assert "removed j2, j3, j2_child" in removed.message


def test_removing_a_joint_drops_its_target_and_keeps_library_poses(figure_state):
    import numpy as np

    s = posing.add_target(figure_state, *figure_state.camera.project(np.array([0.1, 0.2, 0]))[0])
    effector = s.doc.targets[0].effector
    joint = s.tree.effector(effector).joint
    s = editing.remove_joint(replace(s, selected=joint.replace("elbow", "shoulder")))
    assert s.doc.target(effector) is None and "dropped 1 target" in s.message
    wave = dict(s.library)["wave"]
    assert wave.names == s.tree.names


def test_rename_kind_axis_origin_limits_effector(planar_state):
    s = typed(replace(planar_state, selected="j2"), EntryPurpose.JOINT_RENAME, "elbow")
    assert s.selected == "elbow" and s.tree.joint("j3").parent == "elbow"
    s = editing.cycle_kind(s)
    assert s.tree.joint("elbow").kind is JointKind.PRISMATIC
    s = typed(s, EntryPurpose.JOINT_LIMITS, "-20 30")
    assert (s.tree.joint("elbow").lower, s.tree.joint("elbow").upper) == pytest.approx((-0.02, 0.03))
    s = typed(s, EntryPurpose.JOINT_AXIS, "1 0 0")
    assert s.tree.joint("elbow").axis == (1.0, 0.0, 0.0)
    s = typed(s, EntryPurpose.JOINT_ORIGIN, "0.2 0 0")
    assert s.tree.joint("elbow").origin_xyz == (0.2, 0.0, 0.0)
    s = typed(s, EntryPurpose.EFFECTOR, "probe 0.05 0 0")
    assert s.tree.effector("probe").joint == "elbow"
    assert "expected a name" in typed(s, EntryPurpose.EFFECTOR, "probe").message
    assert "zero vector" in typed(s, EntryPurpose.JOINT_AXIS, "0 0 0").message
