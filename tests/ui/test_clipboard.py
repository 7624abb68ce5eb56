"""Copy and paste of poses: Ctrl+C puts the pose on screen on the clipboard as a config's
``poses:`` entry holds it, Ctrl+V puts a pose from the clipboard on the arm, through the real
loop and the runner's clipboard; the text format on its own."""

from dataclasses import replace

import pygame
import pytest

from robopose.errors import ConfigError
from robopose.ui import commands as c
from robopose.ui import effects as fx
from robopose.ui.clipboard import MemoryClipboard
from robopose.ui.editor.pose_text import format_pose, parse_pose
from robopose.ui.runner import Runner
from robopose.ui.spine import apply

from .test_new_user_prompts import drive, key

CTRL = pygame.KMOD_LCTRL


def test_ctrl_c_then_ctrl_v_through_the_loop_brings_the_copied_pose_back(figure_state):
    clipboard = MemoryClipboard()
    posed = apply(figure_state, c.SetJoint("l_shoulder", 0.7))
    seen, result = drive(posed, [
        lambda: key(pygame.K_c, "c", CTRL),
        lambda: (key(pygame.K_TAB), key(pygame.K_LEFT)),  # nudge a joint: the pose changes
        lambda: key(pygame.K_v, "v", CTRL),
    ], runner=Runner(clipboard=clipboard))
    assert clipboard.text is not None and "l_shoulder: 0.7" in clipboard.text
    assert "copied the pose" in seen[1].message and "own clipboard" in seen[1].message
    assert seen[2].doc.pose != posed.doc.pose
    assert result.state.doc.pose.q == pytest.approx(posed.doc.pose.q, abs=1e-6)
    assert "pasted a pose" in result.state.message
    # The paste is one undo step: Ctrl+Z goes back to the nudged pose.
    undone = apply(result.state, c.Undo())
    assert undone.doc.pose == seen[2].doc.pose


def test_a_pose_from_a_config_file_pastes_onto_the_arm(figure_state):
    clipboard = MemoryClipboard()
    clipboard.put("  wave: {l_shoulder: 1.0, l_elbow: 0.25}  # from my config\n")
    runner = Runner(clipboard=clipboard)
    state = runner.carry_out(apply(figure_state, c.PastePose()))
    assert state.doc.pose["l_shoulder"] == pytest.approx(1.0)
    assert state.doc.pose["l_elbow"] == pytest.approx(0.25)
    assert state.doc.pose["r_shoulder"] == figure_state.doc.pose["r_shoulder"]  # left as it was


@pytest.mark.parametrize("text, says", [
    (None, "holds no text"),
    ("hello", "no pose"),
    ("{l_shoulder: 1.0, tail: 2}", "no joint 'tail'"),
    ("{l_shoulder: .nan}", "finite number"),
    ("{l_shoulder: [1, 2]}", "finite number"),
    ("{l_shoulder: 1.0", "clipboard:2: YAML"),
])
def test_a_clipboard_that_holds_no_pose_changes_nothing_and_says_why(figure_state, text, says):
    state = apply(figure_state, c.Pasted(text))
    assert state.doc == figure_state.doc and state.history == figure_state.history
    assert says in state.message


def test_the_copy_is_queued_for_the_runner_and_its_outcome_reported(figure_state):
    state = apply(figure_state, c.CopyPose())
    assert isinstance(state.effects[-1], fx.CopyText) and state.effects[-1].what == "pose"
    shared = apply(replace(state, effects=()), c.Copied("pose", True))
    assert shared.message == "copied the pose; Ctrl+V pastes it"


def test_the_pose_text_round_trips_and_clips_and_follows_mimic_rules():
    from robopose.model import Joint, JointKind, JointTree, Mimic

    tree = JointTree([
        Joint("a", None, JointKind.REVOLUTE, (0, 0, 1), (0, 0, 0), lower=-1.0, upper=1.0),
        Joint("b", "a", JointKind.REVOLUTE, (0, 1, 0), (0, 0, 0.1), lower=-1.0, upper=1.0),
        Joint("f", "b", JointKind.REVOLUTE, (0, 1, 0), (0, 0, 0.1), lower=-0.02, upper=0.02,
              mimic=Mimic("b", 0.01, 0.0)),
    ], [])
    pose = tree.pose(a=0.123456789, b=-0.5)
    text = format_pose(tree, pose)
    assert text == "{a: 0.123457, b: -0.5}"  # followers are derived, not written
    back, _ = parse_pose(text, tree, tree.zero_pose())
    assert back.q == pytest.approx(pose.q, abs=1e-6)
    clipped, note = parse_pose("{a: 3}", tree, tree.zero_pose())
    assert clipped["a"] == 1.0 and "clipped to the limits: a" in note
    led, note = parse_pose("{f: 0.005}", tree, tree.zero_pose())
    assert led["b"] == pytest.approx(0.5) and led["f"] == pytest.approx(0.005)
    assert "set through their leaders: f" in note
    with pytest.raises(ConfigError, match="characters"):
        parse_pose("{a: 0}" + " " * 200_000, tree, tree.zero_pose())
