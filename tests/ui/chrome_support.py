"""Driving the window's chrome through the editor's real loop: mouse and key events posted
before each frame, a clock that moves 1/60 s per call, and where the chrome's items are."""

import argparse

import pygame

from robopose.cli.edit_panels import with_panels
from robopose.config import load_arm
from robopose.ui.chrome import layout as cl
from robopose.ui.chrome.menus import MENUS, TOOLBAR
from robopose.ui.editor.view import apply_button, library_rows
from robopose.ui.state import Layout, initial_state
from tests.helpers import CONFIGS, ROOT

from .loop_support import drive as loop_drive

DANCE = ROOT / "examples" / "branching_dance.yaml"
QUIET = 12  # frames between two clicks that must not make a double-click (> 0.35 s)


def figure(animation=True):
    """The branching figure (it has a mirror map and a config pose), with its dance open (its
    own poses in the library), as ``robopose edit CONFIG ANIM`` sets it up."""
    arm = load_arm(CONFIGS / "planar_branching.yaml")
    args = argparse.Namespace(animation=DANCE if animation else None, port=None, connect=False,
                              live=False, play=False)
    return with_panels(initial_state(arm, layout=Layout(1280, 800)), arm, args)


def drive(state, runtime, frames):
    """Run the loop for ``frames`` (callables or None, one per frame); the states each frame
    began with, and the last."""
    seen, result = loop_drive(state, frames, runner=runtime)
    return seen, result.state


def post(kind, **attrs):
    pygame.event.post(pygame.event.Event(kind, **attrs))


def press(x, y, button=1):
    post(pygame.MOUSEBUTTONDOWN, pos=(int(x), int(y)), button=button)


def release(x, y, button=1):
    post(pygame.MOUSEBUTTONUP, pos=(int(x), int(y)), button=button)


def move(x, y, buttons=(0, 0, 0)):
    post(pygame.MOUSEMOTION, pos=(int(x), int(y)), rel=(0, 0), buttons=buttons)


def click(x, y, button=1):
    press(x, y, button)
    release(x, y, button)


def key(k, mod=0, text=""):
    post(pygame.KEYDOWN, key=k, mod=mod, unicode=text)
    if text:
        post(pygame.TEXTINPUT, text=text)


def centre(rect):
    x, y, w, h = rect
    return x + w / 2, y + h / 2


def title(state, name):
    """The centre of menu ``name``'s title [px]."""
    index = [m.title for m in MENUS].index(name)
    return centre(cl.title_rects(state)[index])


def entry(state, menu, label):
    """The centre of entry ``label`` of ``menu`` (open) [px]."""
    index = [m.title for m in MENUS].index(menu)
    labels = [e.label if e is not None else None for e in MENUS[index].entries]
    return centre(cl.entry_rects(state, index)[labels.index(label)])


def tool(state, label):
    """The centre of the toolbar button ``label`` [px]."""
    return centre(cl.tool_rects(state)[[t for t, _ in TOOLBAR].index(label)])


def pose_row(state, index):
    """The centre of library pose ``index``'s row in the side panel [px]."""
    return centre(dict(library_rows(state))[index])


def apply_at(state):
    return centre(apply_button(state))
