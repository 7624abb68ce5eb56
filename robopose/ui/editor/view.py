"""The editor's side panel (joints, targets, pose library) and status bar. Draws, never changes."""

from __future__ import annotations

import math

import pygame

from robopose.model import JointKind
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.geometry import LimitSide, arm_geometry
from robopose.ui.draw.style import Colour, Theme, mix
from robopose.ui.editor.collisions import clearance_text, look
from robopose.ui.editor.editing import display_value
from robopose.ui.editor.library import entries
from robopose.ui.state import PANEL_WIDTH, STATUS_HEIGHT, EditorState

ROW = 19  # [px] line height of the panel
TEXT = 18  # [px] font size of the panel
HEAD = 20  # [px] font size of section headings
PAD = 12  # [px]


def _value_text(kind: JointKind, value: float) -> str:
    unit = "°" if kind is JointKind.REVOLUTE else " mm"
    return f"{display_value(kind, value):+8.1f}{unit}"


def _limits_text(kind: JointKind, lower: float, upper: float) -> str:
    if not (math.isfinite(lower) and math.isfinite(upper)):
        return "continuous"
    lo, hi = display_value(kind, lower), display_value(kind, upper)
    return f"[{lo:.0f}, {hi:.0f}]"


def _heading(surface: pygame.Surface, text: str, x: int, y: int, theme: Theme) -> int:
    pr.text(surface, text, (x, y), HEAD, theme.text_dim)
    return y + ROW + 4


def _bar(surface: pygame.Surface, x: int, y: int, w: int, fraction: float, colour: Colour,
         theme: Theme) -> None:
    """A thin gauge of where a value sits between its limits."""
    pygame.draw.rect(surface, theme.panel_edge, (x, y, w, 3))
    if 0.0 <= fraction <= 1.0:
        pygame.draw.rect(surface, colour, (x + int(fraction * (w - 4)), y - 2, 4, 7))


def draw_panel(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    width, height = surface.get_size()
    x0 = width - PANEL_WIDTH
    pygame.draw.rect(surface, theme.panel, (x0, 0, PANEL_WIDTH, height - STATUS_HEIGHT))
    pygame.draw.line(surface, theme.panel_edge, (x0, 0), (x0, height - STATUS_HEIGHT))
    x, y = x0 + PAD, PAD
    arm, tree, pose = state.doc.arm, state.tree, state.doc.pose
    title = arm.name + (" *" if state.dirty else "")
    pr.text(surface, title, (x, y), 24, theme.label)
    y += 30
    y = _heading(surface, "JOINTS", x, y, theme)
    geo = arm_geometry(tree, pose)
    movable = [i for i, j in enumerate(tree.joints) if j.movable]
    bottom = height - STATUS_HEIGHT - PAD
    poses = entries(state)
    reserve = ROW * (5 + len(state.doc.targets) + min(len(poses), 6))
    rows = max(3, (bottom - reserve - y) // (ROW + 6))
    name = state.selected
    selected = tree.index(name) if name is not None and name in tree else None
    first = 0
    if selected in movable and movable.index(selected) >= rows:
        first = movable.index(selected) - rows + 1
    for i in movable[first : first + rows]:
        joint = tree.joints[i]
        at_limit = geo.limit_sides[i] is not LimitSide.NONE
        colour = theme.at_limit if at_limit else theme.label
        if i == selected:
            pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.18),
                             (x0 + 4, y - 2, PANEL_WIDTH - 8, ROW + 6), border_radius=4)
        pr.text(surface, joint.name, (x, y), TEXT, colour)
        pr.text(surface, _value_text(joint.kind, pose.q[i]), (x0 + 205, y), TEXT, colour,
                anchor="topright")
        pr.text(surface, _limits_text(joint.kind, joint.lower, joint.upper),
                (x0 + PANEL_WIDTH - PAD, y), TEXT - 3, theme.text_dim, anchor="topright")
        if math.isfinite(joint.lower) and math.isfinite(joint.upper) and joint.upper > joint.lower:
            fraction = (pose.q[i] - joint.lower) / (joint.upper - joint.lower)
            kind_colour = theme.revolute if joint.kind is JointKind.REVOLUTE else theme.prismatic
            _bar(surface, x, y + ROW, 193, fraction, theme.at_limit if at_limit else kind_colour,
                 theme)
        y += ROW + 6
    if len(movable) > rows:
        pr.text(surface, f"... {len(movable)} joints (Tab scrolls)", (x, y), TEXT - 3,
                theme.text_dim)
        y += ROW
    y += 6
    y = _heading(surface, "TARGETS", x, y, theme)
    if not state.doc.targets:
        pr.text(surface, "double-click to place one", (x, y), TEXT - 2, theme.text_dim)
        y += ROW
    errors = dict(state.solver.errors)
    for t in state.doc.targets:
        reached = t.effector not in state.unreachable
        colour = theme.target if reached else theme.unreachable
        if t.effector == state.selected_target:
            pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.18),
                             (x0 + 4, y - 2, PANEL_WIDTH - 8, ROW + 2), border_radius=4)
        pr.text(surface, t.effector, (x, y), TEXT, colour)
        err = errors.get(t.effector)
        short = " would collide" if t.effector in state.blocked else " unreachable"
        info = "" if err is None else f"{err * 1000:.1f} mm" + ("" if reached else short)
        pr.text(surface, info, (x0 + PANEL_WIDTH - PAD - 44, y), TEXT - 2, colour,
                anchor="topright")
        pr.text(surface, f"w {t.weight:g}", (x0 + PANEL_WIDTH - PAD, y), TEXT - 3,
                theme.text_dim, anchor="topright")
        y += ROW + 2
    y += 8
    y = _heading(surface, "POSES (P save, L next, A apply, I key)", x, y, theme)
    if not poses:
        pr.text(surface, "none yet", (x, y), TEXT - 2, theme.text_dim)
    first = max(0, state.library_index - 5)
    for k, entry in enumerate(poses[first:first + 6], start=first):
        mark = k == state.library_index
        pr.text(surface, ("> " if mark else "  ") + entry.name, (x, y), TEXT,
                theme.selected if mark else theme.label)
        pr.text(surface, entry.home.value, (x0 + PANEL_WIDTH - PAD, y), TEXT - 3,
                theme.text_dim, anchor="topright")  # where it lives: config or animation
        y += ROW


def status_parts(state: EditorState) -> list[tuple[str, bool]]:
    """The status bar's items, left to right, each with whether it is a warning."""
    solver = state.solver
    parts = [(f"solver: {solver.note}", False)]
    if solver.errors:
        worst = max(e for _, e in solver.errors)
        parts.append((f"worst residual {worst * 1000:.2f} mm", False))
        plain = state.unreachable - state.blocked
        if plain:
            parts.append(("unreachable: " + ", ".join(sorted(plain)), True))
        if state.blocked:
            parts.append(("unreachable without a collision: " + ", ".join(sorted(state.blocked)),
                          True))
    found = look(state.doc.arm, state.doc.pose)
    if found is not None:
        parts.append((clearance_text(found) or "no pairs", found.collides))
        parts.append(("avoid: on (C)" if state.avoid else "avoid: OFF (C)", not state.avoid))
    file = str(state.path) if state.path else "(no file)"
    parts.append((file + (" *unsaved" if state.dirty else ""), False))
    return parts


def draw_status(surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
    width, height = surface.get_size()
    y0 = height - STATUS_HEIGHT
    pygame.draw.rect(surface, theme.panel, (0, y0, width, STATUS_HEIGHT))
    pygame.draw.line(surface, theme.panel_edge, (0, y0), (width, y0))
    x, mid = 10, y0 + STATUS_HEIGHT // 2
    for k, (text, warning) in enumerate(status_parts(state)):
        if k:
            x = pr.text(surface, "|", (x + 10, mid), TEXT, theme.text_dim, anchor="midleft").right + 10
        colour = theme.unreachable if warning else theme.label
        x = pr.text(surface, text, (x, mid), TEXT, colour, anchor="midleft").right
    if state.message:
        pr.text(surface, state.message, (width - 10, mid), TEXT,
                theme.text_dim, anchor="midright")
