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


LIBRARY_ROWS = 6  # library poses shown at once (the list scrolls with the selection)
BUTTON_HEIGHT = 24  # [px] the Apply button under the library list


def _library_top(height: int) -> int:
    """y [px] of the library section's heading: the section sits at the panel's bottom."""
    return height - STATUS_HEIGHT - PAD - BUTTON_HEIGHT - 8 - ROW * LIBRARY_ROWS - (ROW + 4)


def library_first(state: EditorState, count: int) -> int:
    """The first library pose shown: the list scrolls so the selected one is in view."""
    return max(0, min(state.library_index - LIBRARY_ROWS + 1, count - LIBRARY_ROWS))


def library_rows(state: EditorState) -> list[tuple[int, tuple[int, int, int, int]]]:
    """The library poses shown in the side panel: (index into the library, row rect [px])."""
    width, height = state.layout.width, state.layout.height
    x0, y = width - PANEL_WIDTH, _library_top(height) + ROW + 4
    count = len(entries(state))
    first = library_first(state, count)
    return [(k, (x0 + 4, y + (k - first) * ROW, PANEL_WIDTH - 8, ROW))
            for k in range(first, min(count, first + LIBRARY_ROWS))]


def apply_button(state: EditorState) -> tuple[int, int, int, int]:
    """The Apply button under the library list [px]."""
    width, height = state.layout.width, state.layout.height
    y = _library_top(height) + ROW + 4 + ROW * LIBRARY_ROWS + 4
    return (width - PANEL_WIDTH + PAD, y, 90, BUTTON_HEIGHT)


def library_row_at(state: EditorState, x: float, y: float) -> int | None:
    """The index of the library pose whose row is at (x, y) [px], if any."""
    for index, (rx, ry, rw, rh) in library_rows(state):
        if rx <= x < rx + rw and ry <= y < ry + rh:
            return index
    return None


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
    bottom = _library_top(height) - 6
    reserve = ROW * (4 + max(len(state.doc.targets), 1)) + 8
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
    _draw_targets(surface, state, theme, x0, _heading(surface, "TARGETS", x, y, theme))
    _draw_library(surface, state, theme, x0)


def _draw_targets(surface: pygame.Surface, state: EditorState, theme: Theme, x0: int,
                  y: int) -> None:
    x = x0 + PAD
    if not state.doc.targets:
        pr.text(surface, "double-click to place one", (x, y), TEXT - 2, theme.text_dim)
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


def _draw_library(surface: pygame.Surface, state: EditorState, theme: Theme, x0: int) -> None:
    """The pose library as a list: click selects, double-click applies, drag keys, right-click
    opens its menu; each pose says where it lives (config or animation)."""
    x = x0 + PAD
    _heading(surface, "POSES (click, drag to the timeline)", x, _library_top(surface.get_height()),
             theme)
    poses = entries(state)
    rows = library_rows(state)
    if not poses:
        ry = _library_top(surface.get_height()) + ROW + 4
        pr.text(surface, "none yet: P saves the pose on screen", (x, ry), TEXT - 2, theme.text_dim)
    for k, (rx, ry, rw, rh) in rows:
        entry = poses[k]
        mark = k == state.library_index
        if mark:
            pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.18), (rx, ry, rw, rh),
                             border_radius=4)
        pr.text(surface, entry.name, (x, ry + 1), TEXT, theme.selected if mark else theme.label)
        pr.text(surface, entry.home.value, (x0 + PANEL_WIDTH - PAD, ry + 2), TEXT - 3,
                theme.text_dim, anchor="topright")  # where it lives: config or animation
    if len(poses) > LIBRARY_ROWS:
        first = library_first(state, len(poses))
        pr.text(surface, f"{first + 1}-{first + len(rows)} of {len(poses)}",
                (x0 + PANEL_WIDTH - PAD, _library_top(surface.get_height())), TEXT - 3,
                theme.text_dim, anchor="topright")
    bx, by, bw, bh = apply_button(state)
    live = bool(poses)
    pygame.draw.rect(surface, mix(theme.panel, theme.selected, 0.25 if live else 0.06),
                     (bx, by, bw, bh), border_radius=5)
    pr.text(surface, "Apply", (bx + bw // 2, by + bh // 2), TEXT,
            theme.label if live else theme.text_dim, anchor="center")
    pr.text(surface, "right-click a pose: rename, mirror, delete", (bx + bw + 10, by + bh // 2),
            TEXT - 5, theme.text_dim, anchor="midleft")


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
