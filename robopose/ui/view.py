"""Draw the whole editor window from a state: viewport, panel, status bar, dialogs, help.

Reads the state, never changes it.
"""

from __future__ import annotations

from functools import lru_cache

import pygame

from robopose.model import JointKind
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.geometry import Scene
from robopose.ui.draw.scene import draw_scene
from robopose.ui.draw.style import DEFAULT_OPTIONS, DEFAULT_THEME, DrawOptions, Theme
from robopose.ui.editor.collisions import look
from robopose.ui.editor.editing import display_value
from robopose.ui.editor.view import draw_panel, draw_status
from robopose.ui.input import HELP
from robopose.ui.panels import draw_panels, draw_viewport_extras
from robopose.ui.state import DragKind, EditorState
from robopose.ui.timeline.keys import PANEL_HELP

VIEW_OPTIONS = DrawOptions(unit=1.0)  # the window keeps one size of lines and text


def scene_of(state: EditorState) -> Scene:
    doc = state.doc
    found = look(doc.arm, doc.pose)
    return Scene(
        doc.arm.tree,
        doc.pose,
        targets=doc.target_points,
        unreachable=state.unreachable,
        selected=state.selected,
        hovered=state.hovered,
        selected_target=state.selected_target,
        ghosts=state.timeline.onion_poses() if state.timeline is not None else (),
        colliding=found.colliding if found is not None else frozenset(),
        contacts=found.points if found is not None else (),
    )


@lru_cache(maxsize=2)
def _shade(size: tuple[int, int], alpha: int) -> pygame.Surface:
    shade = pygame.Surface(size, pygame.SRCALPHA)
    shade.fill((0, 0, 0, alpha))
    return shade


def _box(surface: pygame.Surface, lines: list[tuple[str, tuple]], theme: Theme,
         width: int) -> None:
    """A centred dialog with ``lines`` of (text, colour)."""
    w, h = surface.get_size()
    height = 28 * len(lines) + 24
    rect = pygame.Rect((w - width) // 2, (h - height) // 2, width, height)
    pygame.draw.rect(surface, theme.panel, rect, border_radius=8)
    pygame.draw.rect(surface, theme.selected, rect, 2, border_radius=8)
    for k, (text, colour) in enumerate(lines):
        pr.text(surface, text, (rect.x + 18, rect.y + 14 + 28 * k), 22, colour)


def _help(surface: pygame.Surface, theme: Theme) -> None:
    w, h = surface.get_size()
    surface.blit(_shade((w, h), 228), (0, 0))
    x, y = 40, 30
    pr.text(surface, "robopose edit: keys and mouse", (x, y), 28, theme.selected)
    y += 40
    entries = HELP + PANEL_HELP
    # One column when it fits, else two in a smaller font.
    size, line, key_w = (20, 23, 330) if y + 23 * len(entries) + 40 <= h else (16, 18, 250)
    rows = len(entries) if size == 20 else -(-len(entries) // 2)
    column_w = (w - 2 * x) // 2
    for k, (keys, action) in enumerate(entries):
        cx, cy = x + (k // rows) * column_w, y + (k % rows) * line
        pr.text(surface, keys, (cx, cy), size, theme.label)
        pr.text(surface, action, (cx + key_w, cy), size, theme.text_dim)
    pr.text(surface, "H or Esc closes this help", (x, y + rows * line + 10), 20, theme.selected)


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
    else:
        return
    x, y = drag.last
    pr.text(surface, text, (x + 18, y + 18), 20, theme.selected, True, "topleft",
            theme.background)


def draw_editor(
    surface: pygame.Surface,
    state: EditorState,
    theme: Theme = DEFAULT_THEME,
    options: DrawOptions = VIEW_OPTIONS,
) -> None:
    """Draw the editor window for ``state`` onto ``surface`` (the window, or any Surface)."""
    vx, vy, vw, vh = state.layout.viewport
    width, height = surface.get_size()
    vw, vh = min(vw, width - vx), min(vh, height - vy)
    viewport = surface.subsurface(pygame.Rect(vx, vy, vw, vh))
    draw_scene(viewport, state.camera, scene_of(state), theme, options or DEFAULT_OPTIONS)
    pr.text(viewport, "H: help", (vw - 10, 8), 18, theme.text_dim, anchor="topright")
    _drag_readout(viewport, state, theme)
    draw_viewport_extras(viewport, state, theme)
    draw_panel(surface, state, theme)
    draw_panels(surface, state, theme)
    draw_status(surface, state, theme)
    if state.help:
        _help(surface, theme)
    if state.question is not None:
        _box(surface, [(state.question.value, theme.label),
                       ("Y / Enter: yes      N / Esc: no", theme.text_dim)], theme, 620)
    elif state.entry is not None:
        _box(surface, [(f"Type the {state.entry.purpose.value}:", theme.label),
                       (state.entry.text + "_", theme.selected),
                       ("Enter: apply      Esc: cancel", theme.text_dim)], theme, 620)
