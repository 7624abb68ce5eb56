"""apply(): every command reaches its handler; questions and entries are modal."""

import pytest

from robopose.ui import commands as c
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.spine import apply
from robopose.ui.state import EntryPurpose, Question


def test_unknown_commands_raise(planar_state):
    with pytest.raises(TypeError):
        apply(planar_state, object())


def test_a_short_session(planar_state):
    s = apply(planar_state, c.SelectJoint(1))
    assert s.selected == "j2"
    s = apply(s, c.Nudge(10, False))
    s = apply(s, c.SetView(ViewPreset.FRONT))
    s = apply(s, c.SetView(ViewPreset.TOP))
    s = apply(s, c.Undo())
    assert s.doc.pose["j2"] == 0.0
    s = apply(s, c.Redo())
    assert s.doc.pose["j2"] > 0
    s = apply(s, c.SetJoint("j3", 0.5))
    assert s.doc.pose["j3"] == 0.5


def test_pointer_over_the_panel_is_ignored(planar_state):
    assert apply(planar_state, c.Press(1270, 50)) is planar_state
    assert apply(planar_state, c.DoubleClick(1270, 50)) is planar_state


def test_double_click_left_adds_and_right_removes(planar_state):
    s = apply(planar_state, c.Press(300, 200))
    s = apply(s, c.Release(300, 200))
    s = apply(s, c.DoubleClick(300, 200))
    assert s.drag is None and len(s.doc.targets) == 1
    x, y = s.camera.project(s.doc.targets[0].position)[0]
    s = apply(s, c.DoubleClick(x, y, c.Button.RIGHT))
    assert s.doc.targets == ()


def test_right_drag_pans_and_wheel_zooms(planar_state):
    s = apply(planar_state, c.Press(300, 300, c.Button.RIGHT))
    s = apply(s, c.Motion(340, 300))
    s = apply(s, c.Release(340, 300, c.Button.RIGHT))
    assert s.camera.target != planar_state.camera.target and s.history.undo == ()
    s = apply(s, c.Wheel(300, 300, 2))
    assert s.camera.scale > planar_state.camera.scale


def test_questions_block_other_commands(figure_state):
    s = apply(figure_state, c.RemoveSelectedJoint())
    assert s.question is Question.REMOVE_JOINT
    assert apply(s, c.Nudge(1)) is s
    s = apply(s, c.Answer(False))
    assert s.question is None and s.tree == figure_state.tree


def test_entries_take_text_until_commit(planar_state):
    s = apply(planar_state, c.BeginEntry(EntryPurpose.JOINT_VALUE))
    assert apply(s, c.Undo()) is s
    s = apply(s, c.EntryBackspace())
    s = apply(s, c.EntryInput("90"))
    s = apply(s, c.EntryCommit())
    assert s.doc.pose["j1"] == pytest.approx(1.5707963, abs=1e-6)


def test_library_and_structure_commands(figure_state):
    s = apply(figure_state, c.LibraryApply())
    assert s.doc.pose["l_shoulder"] == 1.0
    s = apply(s, c.MirrorPose())
    assert s.doc.pose["r_shoulder"] == -1.0
    s = apply(s, c.AddChildJoint())
    assert "waist_child" in s.tree
    s = apply(s, c.CycleKind())
    s = apply(s, c.LibrarySelect(1))
    s = apply(s, c.LibraryDelete())
    s = apply(s, c.Answer(True))
    assert s.library == ()
    s = apply(s, c.ToggleHelp())
    assert s.help
    s = apply(s, c.RequestQuit())
    assert s.question is Question.QUIT


def test_editor_logic_imports_no_pygame():
    import subprocess
    import sys

    modules = ["state", "commands", "editor.posing", "editor.session", "editor.editing",
               "editor.structure", "editor.picking", "draw.camera", "draw.geometry", "draw.style",
               "editor.recovery"]
    code = "; ".join(f"import robopose.ui.{m}" for m in modules)
    code += "; import sys; print('pygame' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
