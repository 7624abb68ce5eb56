"""The timeline strip draws every state it can be in, headless."""

from dataclasses import replace

import pygame
import pytest

from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.timeline import edit as te
from robopose.ui.timeline.layout import StripLayout, strip_for
from robopose.ui.timeline.state import initial_timeline
from robopose.ui.timeline.view import draw_timeline

from .timeline_support import omx_arm


@pytest.fixture
def surface():
    return pygame.Surface((980, 772))


def states():
    arm = omx_arm()
    empty = initial_timeline(arm)
    one = te.apply_timeline(empty, te.AddLibraryKey("rest", arm.named_pose("rest")))
    fast = te.apply_timeline(replace(one, playhead=0.2),
                             te.AddKey(arm.named_pose("home").replace({"joint1": 1.5})))
    held = te.apply_timeline(fast, te.SetHold(0.3, 0))
    rendering = replace(held, render_progress=(3, 10))
    return [empty, one, fast, held, rendering]


@pytest.mark.parametrize("index", range(5))
def test_draws_without_touching_the_state(surface, index):
    ts = states()[index]
    before = ts
    lay = strip_for((0, 0, 980, 772))
    draw_timeline(surface, ts, lay, DEFAULT_THEME)
    assert ts == before
    # The strip is painted; the area above it is not.
    assert surface.get_at((lay.x + 5, lay.y + lay.height - 3))[:3] == DEFAULT_THEME.panel
    assert surface.get_at((5, 5))[:3] == (0, 0, 0)


def test_marks_show_in_red_where_they_happen(surface):
    ts = states()[2]
    assert ts.marks
    lay = StripLayout(0, 600, 980, 150)
    draw_timeline(surface, ts, lay, DEFAULT_THEME)
    span = ts.span()
    m = ts.marks[0]
    x = round((lay.time_to_x(m.start, span) + lay.time_to_x(m.end, span)) / 2)
    r, g, b, _ = surface.get_at((x, lay.lane_y + 6))
    assert r > g and r > b
