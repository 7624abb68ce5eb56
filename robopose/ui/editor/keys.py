"""Keys of the editor (posing, targets, the pose library, the structure, files) → commands."""

from __future__ import annotations

import pygame

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.document import AimPreset
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.panel import Help, Key
from robopose.ui.state import EditorState, EntryPurpose

# Every key and mouse action, for the help overlay (kept next to the mapping it describes).
HELP: Help = (
    ("left drag on a joint", "turn it (revolute) or slide it (prismatic)"),
    ("left drag on a link", "turn the joint it hangs from"),
    ("left drag on a target", "move the target; the solver follows"),
    ("left drag elsewhere", "orbit the view"),
    ("right / middle / shift+left drag", "pan the view"),
    ("wheel", "zoom about the cursor"),
    ("double-click left", "target for the effector nearest on screen, at the cursor"),
    ("E, Shift+E", "give the selected target to the next / previous effector"),
    ("double-click right", "remove the target under the cursor"),
    ("Tab, Shift+Tab, Up, Down", "select the next / previous joint"),
    ("Left, Right (+Shift)", "nudge the selected joint: 1° or 1 mm (10° or 5 mm)"),
    ("Enter", "type the selected joint's value (° or mm)"),
    ("Space / Shift+Space", "one CCD sweep / solve to a fixed point"),
    ("C", "avoid collisions when solving targets: on / off"),
    ("W, Shift+W, Alt+W", "selected target's weight ×2, ÷2, typed"),
    ("Q, Shift+Q, Alt+Q", "selected target points its effector down / forward / as now"),
    ("left drag on an arrow's tip", "turn the target's direction"),
    ("Delete", "remove the selected target"),
    ("1 2 3 4 5, F", "front, side, top, iso, perspective view; fit the arm"),
    ("P, L / Shift+L, A", "save pose as...; next / previous library pose; apply it"),
    ("R, X, M", "rename / delete the library pose; mirror the current pose"),
    ("Insert or Ctrl+N", "add a child joint to the selected joint"),
    ("Ctrl+Delete", "remove the selected joint and its subtree"),
    ("F2, K", "rename the selected joint; change its kind"),
    ("F3, F4, F5, F6", "set axis, origin, limits; add or move an effector"),
    ("Ctrl+Z, Ctrl+Y", "undo, redo"),
    ("Ctrl+C, Ctrl+V", "copy the pose (as a config's poses: entry); paste a pose onto the arm"),
    ("Ctrl+S", "save the arm config (poses included)"),
    ("H or F1", "this help"),
    ("Esc", "cancel / close"),
    ("Ctrl+Q", "quit"),
)

_VIEWS = {
    pygame.K_1: ViewPreset.FRONT,
    pygame.K_2: ViewPreset.SIDE,
    pygame.K_3: ViewPreset.TOP,
    pygame.K_4: ViewPreset.ISO,
    pygame.K_5: ViewPreset.PERSPECTIVE,
}
_ENTRY_KEYS = {
    pygame.K_F2: EntryPurpose.JOINT_RENAME,
    pygame.K_F3: EntryPurpose.JOINT_AXIS,
    pygame.K_F4: EntryPurpose.JOINT_ORIGIN,
    pygame.K_F5: EntryPurpose.JOINT_LIMITS,
    pygame.K_F6: EntryPurpose.EFFECTOR,
    pygame.K_RETURN: EntryPurpose.JOINT_VALUE,
    pygame.K_KP_ENTER: EntryPurpose.JOINT_VALUE,
    pygame.K_p: EntryPurpose.POSE_NAME,
    pygame.K_r: EntryPurpose.POSE_RENAME,
}


def _ctrl_keys(key: Key) -> list[Command]:
    table: dict[int, Command] = {
        pygame.K_z: c.Redo() if key.shift else c.Undo(),
        pygame.K_y: c.Redo(),
        pygame.K_s: c.Save(),
        pygame.K_q: c.RequestQuit(),
        pygame.K_n: c.AddChildJoint(),
        pygame.K_DELETE: c.RemoveSelectedJoint(),
        pygame.K_c: c.CopyPose(),
        pygame.K_v: c.PastePose(),
    }
    return [table[key.key]] if key.key in table else []


def editor_keys(key: Key, state: EditorState) -> list[Command]:
    """The editor's commands for key (asked last: every key left is the editor's)."""
    shift = key.shift
    if key.key == pygame.K_ESCAPE:
        return [c.Cancel()]
    if key.ctrl:
        return _ctrl_keys(key)
    if key.key == pygame.K_w:
        if key.alt:
            return [c.BeginEntry(EntryPurpose.TARGET_WEIGHT)]
        return [c.ScaleWeight(0.5 if shift else 2.0)]
    if key.key == pygame.K_q:  # the selected target's direction: down, forward, as it points now
        preset = AimPreset.CURRENT if key.alt else AimPreset.FORWARD if shift else AimPreset.DOWN
        return [c.AimTarget(preset)]
    if key.key in _ENTRY_KEYS:
        return [c.BeginEntry(_ENTRY_KEYS[key.key])]
    simple: dict[int, Command] = {
        pygame.K_TAB: c.SelectJoint(-1 if shift else 1),
        pygame.K_UP: c.SelectJoint(-1),
        pygame.K_DOWN: c.SelectJoint(1),
        pygame.K_LEFT: c.Nudge(-1, shift),
        pygame.K_RIGHT: c.Nudge(1, shift),
        pygame.K_SPACE: c.SolveFull() if shift else c.SolveStep(),
        pygame.K_e: c.CycleTargetEffector(-1 if shift else 1),
        pygame.K_DELETE: c.RemoveSelectedTarget(),
        pygame.K_BACKSPACE: c.RemoveSelectedTarget(),
        pygame.K_f: c.FitView(),
        pygame.K_l: c.LibrarySelect(-1 if shift else 1),
        pygame.K_a: c.LibraryApply(),
        pygame.K_x: c.LibraryDelete(),
        pygame.K_m: c.MirrorPose(),
        pygame.K_INSERT: c.AddChildJoint(),
        pygame.K_k: c.CycleKind(),
        pygame.K_c: c.ToggleAvoidance(),
        pygame.K_h: c.ToggleHelp(),
        pygame.K_F1: c.ToggleHelp(),
    }
    if key.key in simple:
        return [simple[key.key]]
    if key.key in _VIEWS:
        return [c.SetView(_VIEWS[key.key])]
    return []
