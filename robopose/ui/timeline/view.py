"""Draw the timeline strip from a :class:`~robopose.ui.timeline.state.TimelineState`.

Key frames are diamonds on a time axis, holds thick bars, each segment a line in its
interpolation's colour, pre-flight excesses red spans with the joint named, the playhead a
vertical line. Reads the state, never changes it.
"""

from __future__ import annotations

from functools import lru_cache

import pygame

from robopose.motion import Interpolation
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.backdrop import nice_step
from robopose.ui.draw.style import Colour, Theme, mix
from robopose.ui.timeline.layer_cache import Layer
from robopose.ui.timeline.layout import StripLayout
from robopose.ui.timeline.state import TimelineState

TEXT = 17  # [px] font size on the strip


def interpolation_colour(theme: Theme, interpolation: Interpolation) -> Colour:
    return {
        Interpolation.SMOOTH: theme.revolute,
        Interpolation.EASE: theme.effector,
        Interpolation.LINEAR: theme.prismatic,
        Interpolation.STEP: theme.fixed,
    }[interpolation]


def _header(surface: pygame.Surface, ts: TimelineState, lay: StripLayout, theme: Theme) -> None:
    y = lay.y + lay.HEADER // 2
    name = ts.path.name if ts.path is not None else "(new animation)"
    parts = [name + (" *" if ts.dirty else ""),
             f"{ts.playhead:5.2f} / {ts.duration:.2f} s",
             ("> playing" if ts.playback.playing else "|| paused") + f"  {ts.playback.speed:g}x",
             "loop" if ts.repeats else "once",
             f"new keys: {ts.new_interpolation.value}",
             "onion" if ts.onion else "no onion"]
    x = lay.x + 10
    for k, text in enumerate(parts):
        colour = theme.label if k < 3 else theme.text_dim
        x = pr.text(surface, text, (x, y), TEXT, colour, anchor="midleft").right + 18
    if ts.render_progress is not None:
        done, total = ts.render_progress
        w = 160
        bx = lay.x + lay.width - lay.right - w
        pygame.draw.rect(surface, theme.panel_edge, (bx, y - 5, w, 10), border_radius=3)
        pygame.draw.rect(surface, theme.effector, (bx, y - 5, int(w * done / max(total, 1)), 10),
                         border_radius=3)
        pr.text(surface, f"render {done}/{total}", (bx - 8, y), TEXT, theme.label,
                anchor="midright")
    elif ts.report is not None or ts.marks:
        hits = sum(m.collision for m in ts.marks)
        lines = sum(m.line for m in ts.marks)
        excesses = len(ts.marks) - hits - lines
        ok = not ts.marks
        problems = ([f"{excesses} excess(es), Ctrl+R retimes"] if excesses else []) + \
            ([f"{hits} collision(s)"] if hits else []) + \
            (["a straight line the arm cannot follow"] if lines else [])
        text = "pre-flight ok" if ok else "pre-flight: " + "; ".join(problems)
        pr.text(surface, text, (lay.x + lay.width - lay.right, y), TEXT,
                theme.effector if ok else theme.at_limit, anchor="midright")


def _ruler(surface: pygame.Surface, lay: StripLayout, span: float, theme: Theme) -> None:
    step = nice_step(max(span * 70.0 / lay.axis_width, 1e-3))
    y = lay.ruler_y
    pygame.draw.line(surface, theme.panel_edge, (lay.axis_x0, y + lay.RULER - 1),
                     (lay.axis_x0 + lay.axis_width, y + lay.RULER - 1))
    k = 0
    while k * step <= span + 1e-9:
        t = k * step
        x = round(lay.time_to_x(t, span))
        pygame.draw.line(surface, theme.grid_major, (x, y + lay.RULER - 7), (x, y + lay.RULER - 1))
        pr.text(surface, f"{t:g}", (x + 3, y + 2), TEXT - 3, theme.text_dim)
        for m in range(1, 5):  # minor ticks
            xm = round(lay.time_to_x(t + m * step / 5, span))
            if xm <= lay.axis_x0 + lay.axis_width:
                pygame.draw.line(surface, theme.grid, (xm, y + lay.RULER - 4),
                                 (xm, y + lay.RULER - 1))
        k += 1


def _lane(surface: pygame.Surface, ts: TimelineState, lay: StripLayout, span: float,
          theme: Theme) -> None:
    mid = lay.lane_mid
    timeline = ts.timeline
    pygame.draw.line(surface, theme.grid, (lay.axis_x0, mid), (lay.axis_x0 + lay.axis_width, mid))
    for m in ts.marks:  # behind the keys: where the motion is over a cap or a limit
        x0, x1 = lay.time_to_x(m.start, span), lay.time_to_x(m.end, span)
        rect = pygame.Rect(round(x0), lay.lane_y + 3, max(3, round(x1 - x0)), lay.LANE - 6)
        pygame.draw.rect(surface, mix(theme.panel, theme.at_limit, 0.35), rect, border_radius=3)
    x_lo, x_hi = lay.axis_x0 - 10, lay.axis_x0 + lay.axis_width + 10
    scale = lay.axis_width / max(span, 1e-9)
    xs = [lay.axis_x0 + k.time * scale for k in timeline.keys]
    for i, key in enumerate(timeline.keys):  # horizontal: no antialiasing needed
        x, xd = xs[i], lay.axis_x0 + key.departure * scale
        xn = xs[i + 1] if i + 1 < len(timeline) else xd
        if xn < x_lo or x > x_hi:
            continue
        colour = interpolation_colour(theme, key.interpolation)
        if key.hold > 0:
            pygame.draw.line(surface, theme.label, (round(x), mid), (round(xd), mid), 7)
        if i + 1 < len(timeline):
            pygame.draw.line(surface, colour, (round(xd), mid), (round(xn), mid), 3)
            if xn - xd > 60:  # a straight-line segment says so, of which effector, and a turn given
                path = ts.animation.paths.get(i)
                turn = "" if path is None or path.turn is None else f", {path.turn.value}"
                label = key.interpolation.value + ("" if path is None else
                                                   f" · line of {path.effector}{turn}")
                if path is not None and pr.text_width(label, TEXT - 4) > xn - xd - 8:
                    label = f"{key.interpolation.value} · line"
                pr.text(surface, label, ((xd + xn) / 2, mid - 5), TEXT - 4, colour,
                        anchor="midbottom")
    label_end = -1e9  # [px] where the last key label ended: labels never overlap
    plain = key_mark(theme.link, theme.link_edge, 6)
    chosen = key_mark(theme.selected, theme.link_edge, 8)
    blits = []
    for i, key in enumerate(timeline.keys):
        x = xs[i]
        if not x_lo <= x <= x_hi:
            continue
        selected = i == ts.selected
        r = 8 if selected else 6
        blits.append((chosen if selected else plain, (round(x) - r - 1, mid - r - 1)))
        if isinstance(key.pose, str) and x - 4 * len(key.pose) > label_end + 4:
            label_end = pr.text(surface, key.pose, (x, mid + r + 1), TEXT - 4, theme.text_dim,
                                anchor="midtop").right
    surface.blits(blits, doreturn=False)


@lru_cache(maxsize=8)
def key_mark(colour: Colour, edge: Colour, r: int) -> pygame.Surface:
    """The strip's key diamond of radius ``r`` [px] with its dark centre, drawn once."""
    size = 2 * r + 3
    out = pygame.Surface((size, size), pygame.SRCALPHA)
    c = r + 1
    pr.polygon(out, colour, [(c, c - r), (c + r, c), (c, c + r), (c - r, c)], True)
    pr.polygon(out, edge, [(c, c - 2), (c + 2, c), (c, c + 2), (c - 2, c)], True)
    return out


def _marks(surface: pygame.Surface, ts: TimelineState, lay: StripLayout, span: float,
           theme: Theme) -> None:
    y = lay.marks_y + 3
    bottom = lay.y + lay.height - 4
    if not ts.marks:
        if len(ts.timeline) < 2:
            hint = "I: key from the pose at the playhead   Shift+I: from the library pose   " \
                   "U: from the interpolated pose"
            pr.text(surface, hint, (lay.axis_x0, y), TEXT - 2, theme.text_dim)
        return
    for shown, m in enumerate(ts.marks):
        if y + 16 > bottom:
            pr.text(surface, f"... and {len(ts.marks) - shown} more",
                    (lay.axis_x0 + lay.axis_width, y - 16), TEXT - 2, theme.at_limit,
                    anchor="topright")
            break
        x = max(lay.axis_x0, min(lay.time_to_x(m.start, span), lay.axis_x0 + lay.axis_width - 260))
        pr.text(surface, f"segment {m.segment}: {m.label} at {m.start:.2f}-{m.end:.2f} s",
                (x, y), TEXT - 2, theme.at_limit)
        y += 16


def _playhead(surface: pygame.Surface, ts: TimelineState, lay: StripLayout, span: float,
              theme: Theme) -> None:
    x = lay.time_to_x(ts.playhead, span)
    top, bottom = lay.ruler_y, lay.marks_y
    pr.line(surface, theme.target, (x, top + 4), (x, bottom), 2.0, True, caps=False)
    pr.polygon(surface, theme.target, [(x - 6, top), (x + 6, top), (x, top + 8)], True)


def draw_timeline(surface: pygame.Surface, ts: TimelineState, lay: StripLayout,
                  theme: Theme) -> None:
    """Draw the timeline strip for ``ts`` into ``lay``'s rectangle of ``surface``."""
    rect = pygame.Rect(lay.x, lay.y, lay.width, lay.height)
    pygame.draw.rect(surface, theme.panel, rect)
    pygame.draw.line(surface, theme.panel_edge, rect.topleft, rect.topright)
    span = ts.span()
    _header(surface, ts, lay, theme)
    pr.text(surface, "time", (lay.x + 10, lay.ruler_y + 2), TEXT - 3, theme.text_dim)
    _ruler(surface, lay, span, theme)
    top = lay.HEADER + lay.RULER  # the lane and the checks: drawn again only when they change
    local = StripLayout(0, -top, lay.width, lay.height)
    key = (ts.timeline, ts.animation.paths, ts.marks, ts.selected, span, lay.width, lay.height,
           theme)
    layer = _LANE.get(key, (lay.width, max(lay.height - top, 1)),
                      lambda target: _lane_layer(target, ts, local, span, theme))
    surface.blit(layer, (lay.x, lay.lane_y))
    _playhead(surface, ts, lay, span, theme)


_LANE = Layer()


def _lane_layer(surface: pygame.Surface, ts: TimelineState, lay: StripLayout, span: float,
                theme: Theme) -> None:
    surface.fill(theme.panel)
    for label, y in (("keys", lay.lane_mid - 8), ("checks", lay.marks_y + 3)):
        pr.text(surface, label, (lay.x + 10, y), TEXT - 3, theme.text_dim)
    _lane(surface, ts, lay, span, theme)
    _marks(surface, ts, lay, span, theme)
