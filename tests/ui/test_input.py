"""pygame events → commands, with synthetic events and a hand-held clock."""

from dataclasses import replace

import pygame
import pytest

from robopose.ui import commands as c
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.input import DOUBLE_CLICK_S, InputMapper
from robopose.ui.panels import HELP
from robopose.ui.state import Entry, EntryPurpose, Question


def down(x, y, button=1):
    return pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(x, y), button=button)


def key(k, mod=0):
    return pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode="")


def test_double_click_needs_the_same_button_in_time_and_place(planar_state):
    m = InputMapper()
    s = planar_state
    assert m.translate(down(100, 100), 0.0, s) == [c.Press(100, 100, c.Button.LEFT, False)]
    assert m.translate(down(102, 101), 0.2, s) == [c.DoubleClick(102, 101, c.Button.LEFT)]
    # a third click starts over
    assert isinstance(m.translate(down(102, 101), 0.3, s)[0], c.Press)
    # too slow
    m2 = InputMapper()
    m2.translate(down(100, 100), 0.0, s)
    assert isinstance(m2.translate(down(100, 100), DOUBLE_CLICK_S + 0.01, s)[0], c.Press)
    # too far
    m3 = InputMapper()
    m3.translate(down(100, 100), 0.0, s)
    assert isinstance(m3.translate(down(120, 100), 0.1, s)[0], c.Press)
    # other button
    m4 = InputMapper()
    m4.translate(down(100, 100, 1), 0.0, s)
    assert m4.translate(down(100, 100, 3), 0.1, s) == [c.Press(100, 100, c.Button.RIGHT, False)]
    # right double-click
    assert m4.translate(down(100, 100, 3), 0.2, s) == [c.DoubleClick(100, 100, c.Button.RIGHT)]


def test_shift_held_makes_a_left_press_pan(planar_state):
    m = InputMapper()
    m.translate(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_LSHIFT, mod=pygame.KMOD_LSHIFT),
                0, planar_state)
    assert m.translate(down(5, 5), 0, planar_state)[0].shift
    m.translate(pygame.event.Event(pygame.KEYUP, key=pygame.K_LSHIFT, mod=0), 0, planar_state)
    assert not m.translate(down(5, 5), 5, planar_state)[0].shift


def test_motion_release_wheel_quit_resize(planar_state):
    m = InputMapper()
    s = planar_state
    assert m.translate(pygame.event.Event(pygame.MOUSEMOTION, pos=(7, 8), rel=(1, 1),
                                          buttons=(0, 0, 0)), 0, s) == [c.Motion(7, 8)]
    assert m.translate(pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(7, 8), button=1), 0, s) == [
        c.Release(7, 8, c.Button.LEFT)]
    assert m.translate(pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=1, precise_y=1.0), 0, s) == [
        c.Wheel(7, 8, 1.0)]
    assert m.translate(pygame.event.Event(pygame.QUIT), 0, s) == [c.RequestQuit()]
    assert m.translate(pygame.event.Event(pygame.VIDEORESIZE, w=900, h=700, size=(900, 700)),
                       0, s) == [c.Resize(900, 700)]


@pytest.mark.parametrize(
    ("event", "expected"),
    [
        (key(pygame.K_TAB), c.SelectJoint(1)),
        (key(pygame.K_TAB, pygame.KMOD_SHIFT), c.SelectJoint(-1)),
        (key(pygame.K_RIGHT), c.Nudge(1, False)),
        (key(pygame.K_LEFT, pygame.KMOD_SHIFT), c.Nudge(-1, True)),
        (key(pygame.K_SPACE), c.SolveStep()),
        (key(pygame.K_SPACE, pygame.KMOD_SHIFT), c.SolveFull()),
        (key(pygame.K_RETURN), c.BeginEntry(EntryPurpose.JOINT_VALUE)),
        (key(pygame.K_z, pygame.KMOD_CTRL), c.Undo()),
        (key(pygame.K_z, pygame.KMOD_CTRL | pygame.KMOD_SHIFT), c.Redo()),
        (key(pygame.K_y, pygame.KMOD_CTRL), c.Redo()),
        (key(pygame.K_s, pygame.KMOD_CTRL), c.Save()),
        (key(pygame.K_q, pygame.KMOD_CTRL), c.RequestQuit()),
        (key(pygame.K_3), c.SetView(ViewPreset.TOP)),
        (key(pygame.K_h), c.ToggleHelp()),
        (key(pygame.K_w), c.ScaleWeight(2.0)),
        (key(pygame.K_w, pygame.KMOD_ALT), c.BeginEntry(EntryPurpose.TARGET_WEIGHT)),
        (key(pygame.K_DELETE, pygame.KMOD_CTRL), c.RemoveSelectedJoint()),
        (key(pygame.K_INSERT), c.AddChildJoint()),
        (key(pygame.K_p), c.BeginEntry(EntryPurpose.POSE_NAME)),
    ],
)
def test_keys(planar_state, event, expected):
    assert InputMapper().translate(event, 0, planar_state) == [expected]


def test_entry_mode_takes_text_and_editing_keys(planar_state):
    s = replace(planar_state, entry=Entry(EntryPurpose.JOINT_VALUE))
    m = InputMapper()
    assert m.translate(pygame.event.Event(pygame.TEXTINPUT, text="4"), 0, s) == [c.EntryInput("4")]
    assert m.translate(key(pygame.K_4), 0, s) == []  # the character came as text
    assert m.translate(key(pygame.K_BACKSPACE), 0, s) == [c.EntryBackspace()]
    assert m.translate(key(pygame.K_RETURN), 0, s) == [c.EntryCommit()]
    assert m.translate(pygame.event.Event(pygame.TEXTINPUT, text="4"), 0, planar_state) == []


def test_question_mode_answers(planar_state):
    s = replace(planar_state, question=Question.QUIT)
    m = InputMapper()
    assert m.translate(key(pygame.K_RETURN), 0, s) == [c.SaveAndQuit()]
    assert m.translate(key(pygame.K_d), 0, s) == [c.Answer(True)]
    assert m.translate(key(pygame.K_y), 0, replace(s, question=Question.REMOVE_JOINT)) == [
        c.Answer(True)]
    assert m.translate(key(pygame.K_ESCAPE), 0, s)[-1] == c.Answer(False)  # after the stop
    assert m.translate(key(pygame.K_TAB), 0, s) == []


def test_help_lists_every_bound_key_family():
    text = " ".join(k for k, _ in HELP)
    for word in ("Tab", "Space", "Ctrl+Z", "Ctrl+S", "double-click", "wheel", "F2", "Insert"):
        assert word in text
