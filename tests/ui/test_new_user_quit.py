"""The quit prompt through the editor's real loop: Enter saves and quits, D discards and quits,
Esc or N cancels; Enter never discards, at this prompt or at any that would throw work away."""

import argparse
from dataclasses import replace

import pygame
import pytest

from robopose.cli.edit import ConfigStorage
from robopose.cli.edit_panels import with_panels
from robopose.config import load_arm, save_arm
from robopose.ui.editor import editing
from robopose.ui.state import Layout, Question, initial_state
from tests.helpers import CONFIGS, ROOT

from .loop_support import drive as loop_drive
from .loop_support import key


def drive(state, frames, frame_count=8, **kwargs):
    return loop_drive(state, frames, max_frames=frame_count, storage=ConfigStorage(), **kwargs)


def ctrl_q():
    key(pygame.K_q, "", pygame.KMOD_CTRL)


@pytest.fixture
def edited(tmp_path):
    """The branching figure from a file of its own, with a pose saved into its library."""
    path = tmp_path / "figure.yaml"
    save_arm(load_arm(CONFIGS / "planar_branching.yaml"), path)
    arm = load_arm(path)
    state = initial_state(arm, path, Layout(1280, 800))
    return editing.save_pose(state, "lean"), path


def test_enter_at_the_quit_prompt_saves_and_quits(edited):
    state, path = edited
    seen, result = drive(state, [ctrl_q, lambda: key(pygame.K_RETURN)])
    assert seen[1].question is Question.QUIT
    assert result.state.quit and not result.state.dirty
    assert "lean" in dict(load_arm(path).poses)


@pytest.mark.parametrize("k, text", [(pygame.K_s, "s")])
def test_s_saves_and_quits_too(edited, k, text):
    state, path = edited
    _, result = drive(state, [ctrl_q, lambda: key(k, text)])
    assert result.state.quit and "lean" in dict(load_arm(path).poses)


def test_d_discards_and_quits(edited):
    state, path = edited
    _, result = drive(state, [ctrl_q, lambda: key(pygame.K_d, "d")])
    assert result.state.quit and result.frames == 2
    assert "lean" not in dict(load_arm(path).poses)


@pytest.mark.parametrize("k, text", [(pygame.K_ESCAPE, ""), (pygame.K_n, "n"),
                                     (pygame.K_y, "y")])
def test_esc_n_and_y_do_not_quit_or_save(edited, k, text):
    state, path = edited
    _, result = drive(state, [ctrl_q, lambda: key(k, text)], frame_count=4)
    assert not result.state.quit and result.state.dirty
    assert "lean" not in dict(load_arm(path).poses)


def test_a_save_that_fails_does_not_quit(edited, tmp_path):
    state, _ = edited
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where a folder should be")
    state = replace(state, path=blocked / "figure.yaml")
    _, result = drive(state, [ctrl_q, lambda: key(pygame.K_RETURN)])
    assert not result.state.quit and result.state.dirty
    assert "not quitting" in result.state.message


def _with_animation(tmp_path, animation_file=True):
    arm = load_arm(CONFIGS / "planar_branching.yaml")
    dance = tmp_path / "dance.yaml"
    dance.write_text((ROOT / "examples" / "branching_dance.yaml").read_text().replace(
        "../configs/", f"{CONFIGS}/"))
    args = argparse.Namespace(animation=dance if animation_file else None, port=None,
                              connect=False, live=False, play=False)
    state, runner = with_panels(initial_state(arm, tmp_path / "arm.yaml", Layout(1280, 800)),
                                arm, args)
    return state, runner, dance


def test_enter_saves_an_edited_animation_before_quitting(tmp_path):
    state, runner, dance = _with_animation(tmp_path)
    before = dance.read_text()
    seen, result = drive(state, [
        lambda: key(pygame.K_PERIOD, "."), lambda: key(pygame.K_d, "d"), ctrl_q,
        lambda: key(pygame.K_RETURN),
    ], frame_count=10, runner=runner)
    assert seen[3].question is Question.QUIT and seen[3].timeline.dirty
    assert result.state.quit
    assert dance.read_text() != before and not result.state.timeline.dirty


def test_an_animation_never_saved_stops_the_quit_and_says_how(tmp_path):
    state, runner, _ = _with_animation(tmp_path, animation_file=False)
    _, result = drive(state, [lambda: key(pygame.K_i, "i"), ctrl_q,
                              lambda: key(pygame.K_RETURN)], frame_count=6, runner=runner)
    assert not result.state.quit and result.state.timeline.dirty
    assert "Ctrl+Shift+E" in result.state.message


def test_enter_does_not_discard_an_animation_for_another_one(tmp_path):
    state, runner, dance = _with_animation(tmp_path)
    seen, result = drive(state, [
        lambda: key(pygame.K_PERIOD, "."), lambda: key(pygame.K_d, "d"),
        lambda: key(pygame.K_n, "N", pygame.KMOD_CTRL | pygame.KMOD_SHIFT),
        lambda: key(pygame.K_RETURN),
    ], frame_count=6, runner=runner)
    assert seen[3].question is Question.DISCARD_ANIMATION_NEW
    assert result.state.question is Question.DISCARD_ANIMATION_NEW  # still asking
    assert result.state.timeline.dirty and result.state.timeline.path == dance
