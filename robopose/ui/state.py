"""The editor's state: plain frozen data, no pygame. Commands turn one state into the next.

:class:`Document` is what undo and redo restore and what is saved: the arm (structure, servos,
named poses), the current pose and the targets. :class:`EditorState` adds everything about the
session: camera, selection, the drag in progress, the solver's last answer, prompts, history.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

import numpy as np

from robopose.model import Arm, JointTree, Pose
from robopose.motion import Animation
from robopose.ui.chrome.state import ChromeState
from robopose.ui.document import Document, History
from robopose.ui.draw.camera import Camera, ViewPreset
from robopose.ui.draw.geometry import default_camera, reach_points
from robopose.ui.effects import Effect
from robopose.ui.hardware.state import HardwareState, SidePage
from robopose.ui.timeline.state import Focus, TimelineQuestion, TimelineState, initial_timeline

PANEL_WIDTH = 300  # [px] the side panel on the right
STATUS_HEIGHT = 28  # [px] the status bar at the bottom
TIMELINE_HEIGHT = 150  # [px] the timeline strip under the viewport
# [px] the menu bar and toolbar drawn over the viewport's top (ui/chrome/layout.py: 6 px in,
# a 24 px bar, 4 px, a 26 px toolbar), and 4 px under them: the arm is framed below them
CHROME_HEIGHT = 64
UNREACHABLE = 0.01  # a target left farther than this fraction of the arm's reach is unreachable


class DragKind(Enum):
    JOINT = "joint"
    TARGET = "target"
    ORBIT = "orbit"
    PAN = "pan"


@dataclass(frozen=True)
class Drag:
    """A mouse drag in progress: what is dragged, where it started [px], the document before it.

    ``anchor`` is a reference angle [rad] or position the drag measures from (None until set);
    ``value`` is the dragged joint's value at the start [rad or m].
    """

    kind: DragKind
    start: tuple[float, float]
    last: tuple[float, float]
    before: Document
    name: str | None = None
    value: float = 0.0
    anchor: float | None = None


@dataclass(frozen=True)
class SolverStatus:
    """The last solver answer: residual per target [m], whether all were reached, sweeps used.

    ``blocked`` names the targets left short only because reaching them would collide (the
    solver reaches them when collisions are not avoided)."""

    errors: tuple[tuple[str, float], ...] = ()
    converged: bool = True
    iterations: int = 0
    note: str = "idle"
    blocked: tuple[str, ...] = ()


class EntryPurpose(Enum):
    """What a line of typed text is for."""

    JOINT_VALUE = "value of the selected joint"
    POSE_NAME = "name for the current pose"
    POSE_RENAME = "new name of the library pose"
    JOINT_RENAME = "new name of the selected joint"
    JOINT_AXIS = "axis x y z of the selected joint"
    JOINT_ORIGIN = "origin x y z [m] of the selected joint"
    JOINT_LIMITS = "limits lower upper of the selected joint"
    EFFECTOR = "effector name x y z [m] on the selected joint"
    TARGET_WEIGHT = "weight of the selected target"
    KEY_HOLD = "hold [s] of the selected key frame"
    ANIMATION_OPEN = "animation file to open"
    ANIMATION_SAVE_AS = "file to save the animation as"
    RENDER_FOLDER = "folder for the rendered PNG frames"
    MARKER_NAME = "new name of the marker nearest the playhead"


@dataclass(frozen=True)
class Entry:
    purpose: EntryPurpose
    text: str = ""


class Question(Enum):
    """What a yes/no prompt asks."""

    QUIT = "There are unsaved changes. Save them before quitting?"
    REMOVE_JOINT = "Remove the selected joint and everything below it?"
    RESTORE = "Restore the unsaved work found in the recovery file?"
    DELETE_POSE = "Delete the selected library pose?"
    DISCARD_ANIMATION_OPEN = TimelineQuestion.DISCARD_FOR_OPEN.value
    DISCARD_ANIMATION_NEW = TimelineQuestion.DISCARD_FOR_NEW.value


@dataclass(frozen=True)
class Layout:
    """Window size [px]; the viewport is what the panel, the timeline strip and the status bar
    leave."""

    width: int = 1280
    height: int = 800
    timeline_height: int = TIMELINE_HEIGHT
    sheet_height: int = 0  # [px] the dope sheet between the viewport and the strip (0: hidden)

    @property
    def viewport(self) -> tuple[int, int, int, int]:
        """(x, y, width, height) of the 3D view [px]."""
        return (0, 0, max(self.width - PANEL_WIDTH, 16),
                max(self.height - STATUS_HEIGHT - self.timeline_height - self.sheet_height, 16))

    @property
    def sheet(self) -> tuple[int, int, int, int]:
        """(x, y, width, height) of the dope sheet under the viewport [px]."""
        _, vy, vw, vh = self.viewport
        return (0, vy + vh, vw, self.sheet_height)

    @property
    def strip(self) -> tuple[int, int, int, int]:
        """(x, y, width, height) of the timeline strip under the viewport [px]."""
        _, vy, vw, vh = self.viewport
        return (0, vy + vh + self.sheet_height, vw, self.timeline_height)

    def in_viewport(self, x: float, y: float) -> bool:
        vx, vy, vw, vh = self.viewport
        return vx <= x < vx + vw and vy <= y < vy + vh


@dataclass(frozen=True)
class EditorState:
    """Everything the editor knows at one moment."""

    doc: Document
    saved: Document
    camera: Camera
    timeline: TimelineState  # an empty animation when none is open, never None
    layout: Layout = field(default_factory=Layout)
    path: Path | None = None
    history: History = field(default_factory=History)
    selected: str | None = None
    selected_target: str | None = None
    hovered: str | None = None
    library_index: int = 0
    drag: Drag | None = None
    solver: SolverStatus = field(default_factory=SolverStatus)
    entry: Entry | None = None
    question: Question | None = None
    help: bool = False
    message: str = ""
    effects: tuple[Effect, ...] = ()
    quit: bool = False
    quit_after_save: bool = False  # "save and quit" asked: quit once everything is saved
    recovery: Path | None = None
    last_autosave: float = 0.0  # [s] clock time of the last autosave
    recovery_written: bool = False  # an autosave went out since the recovery file was deleted
    pending_restore: Document | None = None
    pending_animation: Animation | None = None  # the recovery file's unsaved animation
    hardware: HardwareState = field(default_factory=HardwareState)
    side: SidePage = SidePage.POSE
    focus: Focus = Focus.EDITOR
    avoid: bool = True  # targets are solved keeping clear of collisions (C toggles)
    chrome: ChromeState = field(default_factory=ChromeState)  # menus, tooltips, library drag

    @property
    def tree(self) -> JointTree:
        return self.doc.arm.tree

    @property
    def dirty(self) -> bool:
        """True when the arm (structure or pose library) differs from the saved one."""
        return self.doc.arm != self.saved.arm

    @property
    def library(self) -> tuple[tuple[str, Pose], ...]:
        return self.doc.arm.poses

    @property
    def unreachable(self) -> frozenset[str]:
        """Targets left farther than 1 % of the arm's reach from their effector."""
        limit = UNREACHABLE * max(self.tree.reach, 1e-6)
        return frozenset(n for n, e in self.solver.errors if e > limit)

    @property
    def blocked(self) -> frozenset[str]:
        """The unreachable targets that could be reached, but only through a collision."""
        return self.unreachable & frozenset(self.solver.blocked)


def framed(camera: Camera, tree: JointTree, poses: list[Pose],
           extra: Sequence[Sequence[float] | np.ndarray] = ()) -> Camera:
    """``camera`` zoomed to show the arm at ``poses`` and the ``extra`` points [m]."""
    points = [reach_points(tree, poses)]
    points += [np.reshape(p, (1, 3)) for p in extra]
    # Half the reach around the base, so a folded arm still has room to move in view.
    r = 0.5 * max(tree.reach, 1e-3)
    points.append(np.array([[r, 0, 0], [-r, 0, 0], [0, r, 0], [0, -r, 0], [0, 0, r]]))
    return camera.fit(np.vstack(points), margin=0.1, top=CHROME_HEIGHT)


def initial_state(
    arm: Arm, path: Path | None = None, layout: Layout | None = None,
    view: ViewPreset | None = None,
) -> EditorState:
    """A fresh editor on ``arm`` at its home pose, the camera framing its reach."""
    layout = layout or Layout()
    _, _, vw, vh = layout.viewport
    pose = arm.named_pose("home")
    camera = framed(default_camera(arm.tree, vw, vh, view), arm.tree, [pose])
    doc = Document(arm, pose)
    first = next((j.name for j in arm.tree.joints if j.movable), None)
    return EditorState(doc=doc, saved=doc, camera=camera, layout=layout, path=path,
                       selected=first, message=f"{arm.name}: {len(arm.tree)} joints",
                       timeline=initial_timeline(arm, arm_file=arm.source))


def angle_wrap(a: float) -> float:
    """``a`` [rad] wrapped into (−π, π]."""
    return math.atan2(math.sin(a), math.cos(a))
