"""The panels inside the editor's commands: routing, undo focus, the pose following the
playhead, typed entries and prompts, strip and STOP clicks, a new joint structure."""

from dataclasses import replace
from pathlib import Path

import pygame
import pytest

from robopose.motion import Keyframe, PartialPose
from robopose.ui import commands as c
from robopose.ui import effects as fx
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.state import SidePage, stop_button_rect
from robopose.ui.input import InputMapper
from robopose.ui.spine import apply
from robopose.ui.state import EntryPurpose, Question, initial_state
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.panel import strip_layout
from robopose.ui.timeline.state import Focus, TimelineQuestion

from .timeline_support import omx_arm


@pytest.fixture
def state():
    return initial_state(omx_arm())


def mouse(state, kind, x, y, mapper=None):
    """``state`` after a pygame mouse event at (x, y), through the panels as the loop does."""
    mapper = mapper or InputMapper()
    if kind == pygame.MOUSEMOTION:
        event = pygame.event.Event(kind, pos=(x, y), rel=(0, 0), buttons=(1, 0, 0))
    else:
        event = pygame.event.Event(kind, pos=(x, y), button=1)
    for command in mapper.translate(event, 0.0, state):
        state = apply(state, command)
    return state


def keyed(state):
    """Two key frames: home at 0 s, joint1 at 0.5 rad at 2 s."""
    state = apply(state, c.KeyFromPose())
    state = replace(state, timeline=replace(state.timeline, playhead=2.0))
    state = apply(state, c.SetJoint("joint1", 0.5))
    return apply(state, c.KeyFromPose())


def test_key_from_the_pose_on_screen_and_from_the_library(state):
    state = keyed(state)
    assert len(state.timeline.timeline) == 2 and state.focus is Focus.TIMELINE
    assert state.timeline.timeline.sample(2.0)["joint1"] == pytest.approx(0.5)
    state = replace(state, library_index=1, timeline=replace(state.timeline, playhead=3.0))
    state = apply(state, c.KeyFromLibrary())
    assert state.timeline.timeline[2].pose == state.library[1][0]


def test_undo_works_on_the_panel_edited_last(state):
    state = keyed(state)  # editor edit (SetJoint) between two timeline edits
    state = apply(state, c.Undo())
    assert len(state.timeline.timeline) == 1  # the last edit was the timeline's
    state = apply(state, c.Redo())
    assert len(state.timeline.timeline) == 2
    state = apply(state, c.SetJoint("joint2", 0.1))
    assert state.focus is Focus.EDITOR
    state = apply(state, c.Undo())
    assert state.doc.pose["joint2"] != 0.1 and len(state.timeline.timeline) == 2


def test_scrubbing_and_playing_move_the_pose_on_screen_without_undo_steps(state):
    state = keyed(state)
    steps = len(state.history.undo)
    state = apply(state, te.Scrub(1.0))
    assert state.doc.pose["joint1"] == pytest.approx(state.timeline.timeline.sample(1.0)["joint1"])
    assert len(state.history.undo) == steps


def test_strip_press_scrubs_and_key_drag_retimes(state):
    state = keyed(state)
    lay = strip_layout(state)
    span = state.timeline.span()
    state = mouse(state, pygame.MOUSEBUTTONDOWN, lay.time_to_x(0.5, span), lay.ruler_y + 5)
    assert state.timeline.playhead == pytest.approx(0.5, abs=0.02) and state.drag is None
    state = mouse(state, pygame.MOUSEBUTTONUP, 0, 0)
    x = lay.time_to_x(2.0, span)
    state = mouse(state, pygame.MOUSEBUTTONDOWN, x, lay.lane_mid)
    state = mouse(state, pygame.MOUSEMOTION, lay.time_to_x(2.5, span), lay.lane_mid)
    state = mouse(state, pygame.MOUSEBUTTONUP, 0, 0)
    assert state.timeline.timeline[1].time == pytest.approx(2.5, abs=0.03)
    assert state.timeline.drag is None


def test_stop_button_and_stop_command_end_live_and_playback(state):
    state = replace(state, hardware=replace(state.hardware, live=True),
                    timeline=replace(state.timeline, playback=replace(
                        state.timeline.playback, playing=True)))
    x, y, _, _ = stop_button_rect(state.layout.viewport)
    out = mouse(state, pygame.MOUSEBUTTONDOWN, x + 5, y + 5)
    assert not out.hardware.live and not out.timeline.playback.playing
    assert out.effects[-1] == fx.Hold()
    modal = apply(replace(state, question=Question.QUIT), hs.Stop())
    assert not modal.hardware.live and modal.question is Question.QUIT


def test_typed_entries_for_hold_and_files(state, tmp_path):
    state = keyed(state)
    state = apply(state, c.BeginEntry(EntryPurpose.KEY_HOLD))
    assert state.entry.text == "0"
    for ch in "5":
        state = apply(state, c.EntryBackspace())
        state = apply(state, c.EntryInput(ch))
    state = apply(state, c.EntryCommit())
    assert state.entry is None and state.timeline.timeline[1].hold == 5.0
    state = apply(state, c.BeginEntry(EntryPurpose.ANIMATION_SAVE_AS))
    state = replace(state, entry=replace(state.entry, text=str(tmp_path / "a.yaml")))
    state = apply(state, c.EntryCommit())
    effect = state.effects[-1]
    assert isinstance(effect, fx.WriteAnimation) and effect.path == tmp_path / "a.yaml"
    bad = apply(apply(state, c.BeginEntry(EntryPurpose.KEY_HOLD)), c.EntryInput("x"))
    assert "number of seconds" in apply(bad, c.EntryCommit()).message


def test_unsaved_animation_prompts_before_open_and_before_quit(state):
    state = keyed(state)
    asked = apply(state, tf.OpenFile(Path("other.yaml")))
    assert asked.question is Question.DISCARD_ANIMATION_OPEN
    assert asked.timeline.question is TimelineQuestion.DISCARD_FOR_OPEN
    assert apply(asked, c.Undo()) == asked  # modal
    kept = apply(asked, c.Cancel())
    assert kept.question is None and not kept.effects
    opened = apply(asked, c.Answer(True))
    assert isinstance(opened.effects[-1], fx.ReadAnimation)
    quitting = apply(state, c.RequestQuit())
    assert quitting.question is Question.QUIT and not quitting.quit


def test_hardware_commands_and_the_selected_joint(state):
    out = apply(state, c.TorqueSelected())
    assert "connect" in out.hardware.message  # not connected yet
    connected = replace(state, hardware=replace(state.hardware, status=hs.LinkStatus.CONNECTED))
    out = apply(connected, c.TeachSelected())
    assert out.effects[-1] == fx.ReleaseServos(("joint1",))
    assert apply(state, c.ToggleSidePage()).side is SidePage.HARDWARE


def test_a_structure_edit_carries_the_animation_over(state):
    state = keyed(state)
    state = replace(state, selected="gripper")
    state = apply(state, c.RemoveSelectedJoint())
    state = apply(state, c.Answer(True))
    assert "gripper" not in state.tree
    ts = state.timeline
    assert ts.arm.tree == state.tree and len(ts.timeline) == 2
    assert ts.timeline.sample(2.0)["joint1"] == pytest.approx(0.5)


def test_panel_logic_imports_no_pygame():
    import subprocess
    import sys

    modules = ["timeline.state", "timeline.edit", "timeline.files", "timeline.layout",
               "spine", "hardware.state", "hardware.session", "hardware.playback",
               "hardware.status"]
    code = "; ".join(f"import robopose.ui.{m}" for m in modules)
    code += "; import sys; print('pygame' in sys.modules, 'robopose.sim' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False False"


def test_a_joint_that_becomes_a_follower_hands_its_keys_to_its_leader(state):
    from robopose.model import Mimic
    from robopose.ui.editor.structure import rebuild
    from robopose.ui.timeline.state import rebase

    state = keyed(state)  # home at 0 s, joint1 = 0.5 at 2 s
    ts = state.timeline
    # joint4 alone at 4 s, then joint4 becomes joint1's follower (joint4 = -2 × joint1 + 0.1)
    only_joint4 = ts.timeline.add(Keyframe(4.0, PartialPose(ts.arm.tree, {"joint4": 0.3})))
    ts = replace(ts, animation=ts.animation.with_timeline(only_joint4))
    arm = rebuild(ts.arm, ts.arm.tree.replace_joint("joint4", mimic=Mimic("joint1", -2.0, 0.1)))
    out = rebase(ts, arm)
    assert out.message == "the animation follows the new joint structure"
    keys = out.timeline.keys
    assert len(keys) == 3  # nothing emptied
    assert all("joint4" not in out.timeline.resolved(i).names for i in range(3))
    assert out.timeline.resolved(1)["joint1"] == pytest.approx(0.5)  # its own value wins
    assert out.timeline.resolved(2)["joint1"] == pytest.approx((0.3 - 0.1) / -2.0)
    assert out.timeline.sample(4.0)["joint4"] == pytest.approx(0.3)  # the motion it had
