"""The chrome's commands applied to the editor's state, and what the chrome follows of every
frame (the pointer's motion, the loop's time): pure, no pygame."""

from __future__ import annotations

import math
from dataclasses import replace

from robopose.ui.chrome import commands as cc
from robopose.ui.chrome.commands import ChromeCommand
from robopose.ui.chrome.state import DRAG_START_PX, ContextMenu, LibraryDrag
from robopose.ui.editor import library, posing
from robopose.ui.state import EditorState


def apply_chrome(s: EditorState, command: ChromeCommand) -> EditorState:
    ch = s.chrome
    match command:
        case cc.OpenMenu(index):
            return replace(s, chrome=replace(ch, open_menu=index, context=None, highlight=None))
        case cc.ClosePopups():
            return replace(s, chrome=replace(ch, open_menu=None, context=None, highlight=None))
        case cc.HighlightEntry(index):
            return replace(s, chrome=replace(ch, highlight=index)) if ch.popup else s
        case cc.LibraryChoose(index):
            return choose(s, index)
        case cc.OpenPoseMenu(index, x, y):
            s = choose(s, index)
            return replace(s, chrome=replace(s.chrome, open_menu=None, highlight=None,
                                             context=ContextMenu(index, x, y)))
        case cc.ApplyMirrored():
            return apply_mirrored(s)
        case cc.LibraryDragStart(index, x, y):
            s = choose(s, index)
            return replace(s, chrome=replace(s.chrome, library_drag=LibraryDrag(index, (x, y),
                                                                               (x, y))))
        case cc.LibraryDragMove(x, y):
            drag = ch.library_drag
            if drag is None:
                return s
            moved = drag.moved or math.hypot(x - drag.start[0], y - drag.start[1]) >= DRAG_START_PX
            return replace(s, chrome=replace(ch, library_drag=replace(drag, at=(x, y),
                                                                      moved=moved)))
        case cc.LibraryDragEnd():
            return replace(s, chrome=replace(ch, library_drag=None))
    raise TypeError(f"not a chrome command: {command!r}")


def choose(s: EditorState, index: int) -> EditorState:
    """Library pose ``index`` selected (no undo step: selecting changes no document)."""
    found = library.entries(s)
    if not 0 <= index < len(found):
        return s
    entry = found[index]
    return replace(s, library_index=index, message=f"pose {entry.name} ({entry.home.value})")


def apply_mirrored(s: EditorState) -> EditorState:
    """The selected library pose, mirrored through the config's mirror map, on the arm: one
    undo step."""
    entry = library.selected(s)
    if entry is None:
        return replace(s, message="the pose library is empty (P saves the current pose)")
    arm = s.doc.arm
    if not arm.mirror:
        return replace(s, message="this arm has no mirror map in its config")
    pose = arm.mirrored(entry.over(s.doc.pose).clip(s.tree)).clip(s.tree)
    return posing.commit(s, replace(s.doc, pose=pose), f"applied {entry.name} mirrored")


def close_popups(s: EditorState) -> EditorState:
    """The open menu or context menu closed; on Esc (which applies :class:`Cancel` and
    ``Stop``) a pose being dragged out of the library is let go of too, so its drop keys
    nothing."""
    ch = s.chrome
    if not ch.popup and ch.library_drag is None:
        return s
    return replace(s, chrome=replace(ch, open_menu=None, context=None, highlight=None,
                                     library_drag=None))


def pointed(s: EditorState, x: float, y: float) -> EditorState:
    """The pointer moved to (x, y) [px]: it has not rested anywhere yet (the tooltip's clock
    starts at the next tick)."""
    ch = s.chrome
    if ch.pointer == (x, y):
        return s
    return replace(s, chrome=replace(ch, pointer=(x, y), rest_since=None, highlight=None))


def ticked(s: EditorState, now: float) -> EditorState:
    """The loop's time ``now`` [s], kept only until a resting pointer's tooltip is due, so an
    idle window's state stays as it is."""
    ch = s.chrome
    if ch.pointer is None or ch.rested:
        return s
    since = now if ch.rest_since is None else ch.rest_since
    return replace(s, chrome=replace(ch, now=now, rest_since=since))
