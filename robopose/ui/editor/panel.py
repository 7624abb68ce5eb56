"""The editor's panels: the 3D viewport (posing, targets, camera), the side panel's pose page
(joints, targets, the clickable pose library) and the status bar."""

from __future__ import annotations

import math

import pygame

from robopose.model import JointKind
from robopose.ui import commands as c
from robopose.ui.chrome import commands as cc
from robopose.ui.commands import Command
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.aim import angle_residual
from robopose.ui.draw.geometry import Scene
from robopose.ui.draw.scene import draw_scene
from robopose.ui.draw.style import DrawOptions, Theme
from robopose.ui.draw.target_arrows import draw_target_arrows
from robopose.ui.editor.collisions import look
from robopose.ui.editor.editing import display_value
from robopose.ui.editor.keys import HELP, editor_keys
from robopose.ui.editor.view import apply_button, draw_panel, draw_status, library_row_at
from robopose.ui.hardware.state import SidePage
from robopose.ui.panel import Help, Key, Pointer, PointerKind, Rect, in_rect
from robopose.ui.state import PANEL_WIDTH, STATUS_HEIGHT, DragKind, EditorState
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline.dope_base import window
from robopose.ui.timeline.dope_panel import sheet_layout
from robopose.ui.timeline.layout import StripLayout

VIEW_OPTIONS = DrawOptions(unit=1.0)  # the window keeps one size of lines and text


def scene_of(state: EditorState) -> Scene:
    """What the viewport shows of ``state``: the arm, its targets (not while the timeline is
    scrubbed or played: the arm follows the animation then), collisions, onion ghosts."""
    doc = state.doc
    found = look(doc.arm, doc.pose)
    ts = state.timeline
    following = ts.drag is not None or ts.playback.playing
    return Scene(
        doc.arm.tree,
        doc.pose,
        targets={} if following else doc.target_positions,
        unreachable=state.unreachable,
        selected=state.selected,
        hovered=state.hovered,
        selected_target=state.selected_target,
        ghosts=state.timeline.onion_poses(),
        colliding=found.colliding if found is not None else frozenset(),
        contacts=found.points if found is not None else (),
    )


def _drag_readout(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    """While a joint or a target is dragged, its value or residual beside the cursor."""
    drag = state.drag
    if drag is None or drag.name is None:
        return
    if drag.kind is DragKind.JOINT:
        joint = state.tree.joint(drag.name)
        value = display_value(joint.kind, state.doc.pose[joint.name])
        unit = "°" if joint.kind is JointKind.REVOLUTE else " mm"
        text = f"{joint.name} {value:+.1f}{unit}"
    elif drag.kind is DragKind.TARGET:
        error = dict(state.solver.errors).get(drag.name)
        text = drag.name if error is None else f"{drag.name} {error * 1000:.1f} mm"
        target = state.doc.target(drag.name)
        if target is not None and target.direction is not None:  # and the angle left
            angle = angle_residual(state.tree, state.doc.pose, target.effector, target.direction)
            text += f" {math.degrees(angle):.1f}°"
    else:
        return
    x, y = drag.last
    pr.text(surface, text, (x + 18, y + 18), 20, theme.selected, True, "topleft",
            theme.background)


def viewport_surface(surface: pygame.Surface, state: EditorState) -> pygame.Surface:
    """The part of the window ``surface`` the 3D view covers."""
    vx, vy, vw, vh = state.layout.viewport
    width, height = surface.get_size()
    return surface.subsurface(pygame.Rect(vx, vy, min(vw, width - vx), min(vh, height - vy)))


class Viewport:
    """The 3D view: drags pose joints and targets or move the camera; every key left over is
    the editor's."""

    help: Help = HELP
    interactive = True

    def __init__(self, options: DrawOptions = VIEW_OPTIONS) -> None:
        self.options = options

    def rect(self, state: EditorState) -> Rect | None:
        return state.layout.viewport

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return editor_keys(key, state)

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        x, y = pointer.x, pointer.y
        match pointer.kind:
            case PointerKind.PRESS:
                return [c.Press(x, y, pointer.button, pointer.shift)]
            case PointerKind.MOTION:
                return [c.Motion(x, y)]
            case PointerKind.RELEASE:
                return [c.Release(x, y, pointer.button)]
            case PointerKind.DOUBLE:
                return [c.DoubleClick(x, y, pointer.button)]
            case PointerKind.WHEEL:
                return [c.Wheel(x, y, pointer.steps)]
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        viewport = viewport_surface(surface, state)
        scene = scene_of(state)
        draw_scene(viewport, state.camera, scene, theme, self.options)
        if scene.targets:  # each directed target's arrow, as long as the targets are shown
            draw_target_arrows(viewport, state.camera, state.tree, state.doc.pose, state.doc.targets,
                               state.selected_target, theme)
        pr.text(viewport, "H: help", (viewport.get_width() - 10, 8), 18, theme.text_dim,
                anchor="topright")
        _drag_readout(viewport, state, theme)


class PosePage:
    """The side panel's pose page: joints, targets, and the pose library as a list the mouse
    works: click selects, double-click (or Apply) applies, a drag onto the timeline strip keys
    the pose at the drop time, right-click opens its menu (rename, mirror, delete)."""

    help: Help = (
        ("click / double-click a pose", "pose library: select it / apply it (or Apply)"),
        ("drag a pose onto the timeline", "key frame of it where it is let go"),
        ("right-click a pose", "apply, apply mirrored, key at the playhead, rename, delete"),
    )
    interactive = True

    def rect(self, state: EditorState) -> Rect | None:
        if state.side is not SidePage.POSE:
            return None
        return (state.layout.width - PANEL_WIDTH, 0, PANEL_WIDTH,
                state.layout.height - STATUS_HEIGHT)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return None

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        x, y = pointer.x, pointer.y
        drag = state.chrome.library_drag
        if drag is not None:
            if pointer.kind is PointerKind.MOTION:
                return [cc.LibraryDragMove(x, y)]
            if pointer.kind is PointerKind.RELEASE:
                return [cc.LibraryDragEnd(), *drop(state, x, y)]
            return []
        if self.rect(state) is None or not in_rect(self.rect(state), x, y):
            return None
        row = library_row_at(state, x, y)
        left = pointer.button is c.Button.LEFT
        match pointer.kind:
            case PointerKind.PRESS if row is not None:
                return [cc.LibraryDragStart(row, x, y)] if left else [cc.OpenPoseMenu(row, x, y)]
            case PointerKind.DOUBLE if row is not None:
                return [cc.LibraryChoose(row), c.LibraryApply()] if left else \
                    [cc.OpenPoseMenu(row, x, y)]
            case PointerKind.PRESS | PointerKind.DOUBLE if in_rect(apply_button(state), x, y):
                return [c.LibraryApply()]
            case PointerKind.WHEEL if row is not None:
                return [c.LibrarySelect(-1 if pointer.steps > 0 else 1)]
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        draw_panel(surface, state, theme)


def drop(state: EditorState, x: float, y: float) -> list[Command]:
    """What letting a dragged library pose go at (x, y) [px] does: on the timeline strip or the
    dope sheet's time axis, a key frame of it at the time under the pointer (the playhead goes
    there, as it would for the key); anywhere else, nothing."""
    drag = state.chrome.library_drag
    if drag is None or not drag.moved:
        return []
    t = drop_time(state, x, y)
    return [] if t is None else [tc.Scrub(t), c.KeyFromLibrary()]


def drop_time(state: EditorState, x: float, y: float) -> float | None:
    """The time [s] a pose let go at (x, y) [px] is keyed at, or None off the time axes."""
    strip = StripLayout(*state.layout.strip)
    if state.layout.timeline_height > 0 and strip.contains(x, y):
        return strip.x_to_time(min(x, strip.axis_x0 + strip.axis_width), state.timeline.span())
    sheet = sheet_layout(state)
    if state.layout.sheet_height > 0 and sheet.in_dope(x, y) and x >= sheet.axis_x0:
        start, span = window(state.timeline)
        return max(0.0, sheet.x_to_time(x, start, span))
    return None


class StatusBar:
    """The status bar: solver state, residuals, clearance, the file, the last message."""

    help: Help = ()
    interactive = False

    def rect(self, state: EditorState) -> Rect | None:
        return (0, state.layout.height - STATUS_HEIGHT, state.layout.width, STATUS_HEIGHT)

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return None

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        draw_status(surface, state, theme)
