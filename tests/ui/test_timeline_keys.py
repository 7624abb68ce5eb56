"""Keys of the timeline and hardware panels, through the editor's input module."""

import pygame
import pytest

from robopose.ui import commands as c
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.state import CaptureTarget
from robopose.ui.input import InputMapper
from robopose.ui.panels import HELP
from robopose.ui.state import Entry, EntryPurpose, Question, initial_state
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf

from .timeline_support import omx_arm

CTRL, SHIFT = pygame.KMOD_CTRL, pygame.KMOD_SHIFT


def key(k, mod=0):
    return pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode="", scancode=0)


@pytest.fixture(scope="module")
def state():
    return initial_state(omx_arm())


@pytest.mark.parametrize(("event", "expected"), [
    (key(pygame.K_i), c.KeyFromPose()),
    (key(pygame.K_i, SHIFT), c.KeyFromLibrary()),
    (key(pygame.K_u), te.KeyFromInterpolated()),
    (key(pygame.K_d), te.DeleteKey()),
    (key(pygame.K_t), te.SetInterpolation()),
    (key(pygame.K_PERIOD), te.SelectKey(1)),
    (key(pygame.K_g), te.TogglePlay()),
    (key(pygame.K_g, SHIFT), te.ToggleLoop()),
    (key(pygame.K_RIGHTBRACKET), te.ChangeSpeed(1)),
    (key(pygame.K_HOME), te.Scrub(0.0)),
    (key(pygame.K_F7), c.BeginEntry(EntryPurpose.KEY_HOLD)),
    (key(pygame.K_r, CTRL), te.Retime()),
    (key(pygame.K_r, CTRL | SHIFT), c.BeginEntry(EntryPurpose.RENDER_FOLDER)),
    (key(pygame.K_e, CTRL), tf.SaveAnimation()),
    (key(pygame.K_e, CTRL | SHIFT), c.BeginEntry(EntryPurpose.ANIMATION_SAVE_AS)),
    (key(pygame.K_n, CTRL | SHIFT), tf.NewAnimation()),
    (key(pygame.K_F10), hs.ToggleConnect()),
    (key(pygame.K_F10, SHIFT), hs.SelectPort(1)),
    (key(pygame.K_F11), c.ToggleSidePage()),
    (key(pygame.K_l, CTRL), hs.ToggleLive()),
    (key(pygame.K_b, CTRL), hs.PlayOnBus()),
    (key(pygame.K_t, CTRL), hs.SetTorque(True)),
    (key(pygame.K_g, CTRL | SHIFT), hs.Capture(CaptureTarget.LIBRARY)),
    (key(pygame.K_u, CTRL | SHIFT), c.TeachSelected(every=True)),
])
def test_panel_keys(state, event, expected):
    assert InputMapper().translate(event, 0, state) == [expected]


def test_editor_keys_still_reach_the_editor(state):
    assert InputMapper().translate(key(pygame.K_z, CTRL), 0, state) == [c.Undo()]
    assert InputMapper().translate(key(pygame.K_TAB), 0, state) == [c.SelectJoint(1)]


def test_escape_always_stops_first(state):
    from dataclasses import replace

    m = InputMapper()
    assert m.translate(key(pygame.K_ESCAPE), 0, state) == [hs.Stop(), c.Cancel()]
    asking = replace(state, question=Question.QUIT)
    assert m.translate(key(pygame.K_ESCAPE), 0, asking) == [hs.Stop(), c.Answer(False)]
    typing = replace(state, entry=Entry(EntryPurpose.POSE_NAME))
    assert m.translate(key(pygame.K_ESCAPE), 0, typing) == [hs.Stop(), c.Cancel()]
    assert m.translate(key(pygame.K_i), 0, typing) == []  # letters are text while typing


def test_help_lists_the_panel_keys():
    text = " ".join(k for k, _ in HELP)
    for word in ("STOP", "Ctrl+L", "Ctrl+B", "F10", "F11", "Ctrl+R", "Ctrl+E", "Shift+I"):
        assert word in text
