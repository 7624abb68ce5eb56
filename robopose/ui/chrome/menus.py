"""The menus and the toolbar as data: every action that has a key, grouped as an animator
looks for it, each entry run through the key tables (see :mod:`.menu_table`)."""

from __future__ import annotations

import pygame

from robopose.ui.chrome.menu_table import Menu, MenuEntry, extra_entry, menu_entry
from robopose.ui.hardware.state import SidePage
from robopose.ui.state import EditorState
from robopose.ui.timeline.menu import TIMELINE_MENU

e = menu_entry
K = pygame


def _can_undo(s: EditorState) -> bool:
    return bool(s.history.undo or s.timeline.undo)


def _can_redo(s: EditorState) -> bool:
    return bool(s.history.redo or s.timeline.redo)


def _has_library(s: EditorState) -> bool:
    return bool(s.library) or bool(s.timeline.timeline.library)


def _has_target(s: EditorState) -> bool:
    return s.selected_target is not None


def _has_keys(s: EditorState) -> bool:
    return len(s.timeline.timeline) > 0


def _connected(s: EditorState) -> bool:
    return s.hardware.connected


def _playing(s: EditorState) -> bool:
    return s.timeline.playback.playing


FILE = Menu("File", (
    e("Save arm config", K.K_s, ctrl=True),
    None,
    e("Open animation...", K.K_o, ctrl=True),
    e("Open recent animation", K.K_o, ctrl=True, shift=True,
      enabled=lambda s: bool(s.timeline.recent)),
    e("Save animation", K.K_e, ctrl=True),
    e("Save animation as...", K.K_e, ctrl=True, shift=True),
    e("New animation", K.K_n, ctrl=True, shift=True),
    e("Render frames...", K.K_r, ctrl=True, shift=True, enabled=_has_keys),
    None,
    e("Quit", K.K_q, ctrl=True),
))
EDIT = Menu("Edit", (
    e("Undo", K.K_z, ctrl=True, enabled=_can_undo),
    e("Redo", K.K_y, ctrl=True, enabled=_can_redo),
    None,
    e("Copy pose", K.K_c, ctrl=True),
    e("Paste pose", K.K_v, ctrl=True),
    None,
    e("Next joint", K.K_TAB),
    e("Previous joint", K.K_TAB, shift=True),
    e("Type joint value...", K.K_RETURN),
    e("Nudge joint -1°", K.K_LEFT),
    e("Nudge joint +1°", K.K_RIGHT),
    e("Nudge joint -10°", K.K_LEFT, shift=True),
    e("Nudge joint +10°", K.K_RIGHT, shift=True),
))
POSE = Menu("Pose", (
    e("Solve step (one sweep)", K.K_SPACE),
    e("Solve", K.K_SPACE, shift=True),
    e("Avoid collisions", K.K_c, on=lambda s: s.avoid),
    None,
    e("Save pose as...", K.K_p),
    e("Next library pose", K.K_l, enabled=_has_library),
    e("Previous library pose", K.K_l, shift=True, enabled=_has_library),
    e("Apply library pose", K.K_a, enabled=_has_library),
    e("Rename library pose...", K.K_r, enabled=_has_library),
    e("Delete library pose", K.K_x, enabled=_has_library),
    None,
    e("Mirror pose", K.K_m, enabled=lambda s: bool(s.doc.arm.mirror)),
))
TARGETS = Menu("Targets", (
    e("Next free effector", K.K_e, enabled=_has_target),
    e("Previous free effector", K.K_e, shift=True, enabled=_has_target),
    e("Weight ×2", K.K_w, enabled=_has_target),
    e("Weight ÷2", K.K_w, shift=True, enabled=_has_target),
    e("Type weight...", K.K_w, alt=True, enabled=_has_target),
    e("Remove target", K.K_DELETE, enabled=_has_target),
    None,
    e("Point the effector down", K.K_q, enabled=_has_target),
    e("Point the effector forward", K.K_q, shift=True, enabled=_has_target),
    e("Keep the effector's direction", K.K_q, alt=True, enabled=_has_target),
))
STRUCTURE = Menu("Structure", (
    e("Add child joint", K.K_n, ctrl=True),
    e("Remove joint and subtree", K.K_DELETE, ctrl=True),
    None,
    e("Rename joint...", K.K_F2),
    e("Change joint kind", K.K_k),
    e("Axis...", K.K_F3),
    e("Origin...", K.K_F4),
    e("Limits...", K.K_F5),
    e("Add or move effector...", K.K_F6),
))
VIEW = Menu("View", (
    e("Front", K.K_1),
    e("Side", K.K_2),
    e("Top", K.K_3),
    e("Iso", K.K_4),
    e("Perspective", K.K_5),
    e("Fit the arm", K.K_f),
    None,
    e("Onion skin", K.K_o, on=lambda s: s.timeline.onion),
    e("Hardware page", K.K_F11, on=lambda s: s.side is SidePage.HARDWARE),
))
TIMELINE = Menu("Timeline", (
    e("Key from pose", K.K_i),
    e("Key from library pose", K.K_i, shift=True, enabled=_has_library),
    e("Key interpolated", K.K_u),
    e("Previous key", K.K_COMMA, enabled=_has_keys),
    e("Next key", K.K_PERIOD, enabled=_has_keys),
    e("Delete key", K.K_d, enabled=lambda s: s.timeline.selected is not None),
    e("Cycle interpolation", K.K_t),
    e("Hold...", K.K_F7, enabled=lambda s: s.timeline.selected is not None),
    None,
    e("Play / pause", K.K_g, enabled=_has_keys, on=_playing),
    e("Loop", K.K_g, shift=True, on=lambda s: s.timeline.repeats),
    e("Playhead to start", K.K_HOME),
    e("Playhead to end", K.K_END),
    e("Slower", K.K_LEFTBRACKET),
    e("Faster", K.K_RIGHTBRACKET),
    None,
    e("Retime marked segments", K.K_r, ctrl=True, enabled=_has_keys),
    e("Rename the nearest marker...", K.K_F8),
))
# The dope sheet's, curves view's and transport's own table (less the speed, listed above).
SHEET = Menu("Dope sheet", tuple(extra_entry(label, keys, factory)
                                 for label, keys, factory in TIMELINE_MENU
                                 if keys not in ("[", "]")))
HARDWARE = Menu("Hardware", (
    e("Connect / disconnect", K.K_F10, on=_connected),
    e("Next port", K.K_F10, shift=True),
    e("List ports", K.K_F10, ctrl=True),
    None,
    e("Live", K.K_l, ctrl=True, enabled=_connected, on=lambda s: s.hardware.live),
    e("Play on the bus", K.K_b, ctrl=True, enabled=_connected),
    e("Torque all on / off", K.K_t, ctrl=True, enabled=_connected),
    e("Torque of the selected joint", K.K_t, ctrl=True, shift=True, enabled=_connected),
    e("Teach: release the selected joint", K.K_u, ctrl=True, enabled=_connected),
    e("Teach: release all", K.K_u, ctrl=True, shift=True, enabled=_connected),
    e("Capture pose as key", K.K_g, ctrl=True, enabled=_connected),
    e("Capture pose into library", K.K_g, ctrl=True, shift=True, enabled=_connected),
    e("Record the measured motion", K.K_F9, enabled=_connected, on=lambda s: s.hardware.recording),
    e("Next recording tolerance", K.K_F9, shift=True),
    None,
    e("Calibrate...", K.K_k, ctrl=True),
    e("Adopt the servos' calibration", K.K_k, ctrl=True, shift=True),
    e("Clear the servos' calibration", K.K_k, ctrl=True, alt=True),
    None,
    e("STOP", K.K_ESCAPE),
))
HELP = Menu("Help", (
    e("Keys and mouse", K.K_h, on=lambda s: s.help),
))

MENUS: tuple[Menu, ...] = (FILE, EDIT, POSE, TARGETS, STRUCTURE, VIEW, TIMELINE, SHEET, HARDWARE,
                          HELP)


def _find(menu: Menu, label: str) -> MenuEntry:
    return next(item for item in menu.items if item.label == label)


# The frequent actions, each one of the menu entries (its label, key and enabling with it).
TOOLBAR: tuple[tuple[str, MenuEntry], ...] = (
    ("Step", _find(POSE, "Solve step (one sweep)")),
    ("Solve", _find(POSE, "Solve")),
    ("Key", _find(TIMELINE, "Key from pose")),
    ("Play", _find(TIMELINE, "Play / pause")),
    ("Save", _find(FILE, "Save arm config")),
    ("Undo", _find(EDIT, "Undo")),
    ("Redo", _find(EDIT, "Redo")),
    ("Connect", _find(HARDWARE, "Connect / disconnect")),
    ("Live", _find(HARDWARE, "Live")),
    ("Help", _find(HELP, "Keys and mouse")),
)

# Chords that repeat another entry's action (the menus show the first).
KEY_ALIASES: dict[str, str] = {
    "Ctrl+Shift+Z": "Ctrl+Y", "Up": "Shift+Tab", "Down": "Tab", "Backspace": "Delete",
    "F1": "H", "Insert": "Ctrl+N", "Keypad Enter": "Enter",
}
# Lines of the help overlay that are mouse actions (done with the pointer, no key to list).
POINTER_ONLY: frozenset[str] = frozenset({
    "left drag on a joint", "left drag on a link", "left drag on a target",
    "left drag elsewhere", "right / middle / shift+left drag", "wheel", "double-click left",
    "double-click right", "drag a key / the ruler",
    "click, Shift+click, drag on empty rows", "drag selected keys",
    "wheel, Ctrl+wheel, middle drag", "click a name's triangle", "drag a key in the curves view",
    "left drag on an arrow's tip", "click / double-click a pose", "drag a pose onto the timeline",
    "right-click a pose", "rest on a toolbar button", "click a menu, then an entry",
})
