"""Shared pieces of the dope sheet, curves view and transport tests: a state with the sheet on
screen, pixel positions of keys and rows, and one case per sheet command for the spine's
every-kind test."""

from dataclasses import replace

import pygame

from robopose.ui.spine import apply
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline.curves_geometry import key_points
from robopose.ui.timeline.dope_base import rows, window
from robopose.ui.timeline.dope_layout import ROW_H
from robopose.ui.timeline.dope_panel import sheet_layout

from .loop_support import drive as drive  # the sheet tests run the loop as every other does


def settled(state):
    """``state`` laid out as the loop would after its first command (the sheet given room)."""
    return apply(state, dk.FocusSheet(state.timeline.sheet.focused))


def key_xy(state, index, joint=None):
    """Window pixels of key ``index`` on ``joint``'s row (None: the summary row)."""
    lay = sheet_layout(state)
    start, span = window(state.timeline)
    k = next(k for k, r in enumerate(rows(state.timeline)) if r.joint == joint)
    return lay.time_to_x(state.timeline.timeline[index].time, start, span), \
        lay.row_y(k) + ROW_H // 2


def row_y(state, joint):
    lay = sheet_layout(state)
    k = next(k for k, r in enumerate(rows(state.timeline)) if r.joint == joint)
    return lay.row_y(k) + ROW_H // 2


def time_x(state, t):
    lay = sheet_layout(state)
    start, span = window(state.timeline)
    return lay.time_to_x(t, start, span)


def curve_point(state, cell, joints):
    lay = sheet_layout(state)
    start, span = window(state.timeline)
    for c, x, y, *_ in key_points(state.timeline, lay, joints, start, span):
        if c == cell:
            return x, y
    raise AssertionError(f"{cell} is not drawn")


def mouse(kind, x, y, button=1):
    pygame.event.post(pygame.event.Event(kind, pos=(int(x), int(y)), button=button,
                                         buttons=(1, 0, 0), rel=(0, 0)))


def press(x, y, button=1):
    mouse(pygame.MOUSEBUTTONDOWN, x, y, button)


def move(x, y):
    pygame.event.post(pygame.event.Event(pygame.MOUSEMOTION, pos=(int(x), int(y)), rel=(0, 0),
                                         buttons=(1, 0, 0)))


def release(x, y, button=1):
    mouse(pygame.MOUSEBUTTONUP, x, y, button)


def dope_cases(s):
    """(command, what must hold after it) for every sheet command, on the spine's base state
    (two key frames, at 0 s and 2 s, the playhead at 1 s)."""
    s = settled(s)
    lay = sheet_layout(s)
    x, y = key_xy(s, 1)
    sel = frozenset((1, n) for n in s.timeline.timeline.resolved(1).names)

    def sheet(field):
        return lambda b, a: getattr(a.timeline.sheet, field) != getattr(b.timeline.sheet, field)

    return [
        (dk.ToggleSheet(), lambda b, a: a.timeline.sheet_shown is not b.timeline.sheet_shown),
        (dk.ToggleCurves(), sheet("curves")),
        (dk.ToggleDerivatives(), sheet("derivatives")),
        (dk.ToggleGroup("joint2"), sheet("collapsed")),
        (dk.FocusSheet(True), lambda b, a: a.timeline.sheet.focused),
        (dk.SheetPress(x, y, lay), lambda b, a: a.timeline.sheet.selection == sel),
        (dk.SheetMotion(x + 5, y, lay), lambda b, a: a.timeline == b.timeline),  # no drag
        (dk.SheetRelease(), lambda b, a: a.timeline == b.timeline),
        (dk.SheetWheel(x, 1.0, lay), lambda b, a: a.timeline.sheet.view.span is not None),
        (dk.FrameAll(), lambda b, a: a.timeline.sheet.view.span is None),
        (dk.SelectAllKeys(), lambda b, a: len(a.timeline.sheet.selection)
         == 2 * len(a.tree.independent)),
        (dk.CopyKeys(), lambda b, a: "select keys" in a.message),
        (dk.CutKeys(), lambda b, a: "select keys" in a.message),
        (dk.PasteKeys(), lambda b, a: "nothing copied" in a.message),
        (dk.DuplicateKeys(), lambda b, a: "select keys" in a.message),
        (dk.DeleteKeys(), lambda b, a: "select keys" in a.message),
        (dk.CycleTangent(), lambda b, a: "select keys" in a.message),
        (dk.AddMarker(), lambda b, a: len(a.timeline.markers) == 1),
        (dk.RenameMarker("wave"), lambda b, a: "no marker" in a.message),
        (dk.DeleteMarker(), lambda b, a: "no marker" in a.message),
        (dk.StepFrame(1), lambda b, a: a.timeline.playhead > b.timeline.playhead),
        (dk.SetRangePoint(), lambda b, a: a.timeline.transport.play_in == 1.0),
        (dk.ClearRanges(), lambda b, a: "cleared" in a.message),
    ]


def with_selection(state, cells):
    ts = state.timeline
    return replace(state, timeline=replace(ts, sheet=replace(ts.sheet, selection=frozenset(cells))))


def four_keys():
    """The OpenMANIPULATOR-X with key frames at 0, 1, 2 and 3 s; the one at 1 s sets joint1
    only (a partial key); the sheet is on screen and the playhead at 0 s."""
    from robopose.motion import Keyframe, PartialPose, Timeline
    from robopose.ui.state import initial_state
    from robopose.ui.timeline.state import initial_timeline

    from .timeline_support import omx_arm

    arm = omx_arm()
    tree = arm.tree
    full = [n for n in tree.independent]
    keys = [Keyframe(0.0, PartialPose(tree, {n: 0.0 for n in full})),
            Keyframe(1.0, PartialPose(tree, {"joint1": 0.5})),
            Keyframe(2.0, PartialPose(tree, {n: 0.2 for n in full})),
            Keyframe(3.0, PartialPose(tree, {n: -0.2 for n in full}))]
    timeline = initial_timeline(arm)
    animation = timeline.animation.with_timeline(Timeline(tree, keys))
    state = initial_state(arm)
    state = replace(state, timeline=initial_timeline(arm, animation))
    return settled(state)


def key(k, mod=0, text=""):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))
    if text:
        pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


def wheel(x, y, steps):
    move(x, y)
    pygame.event.post(pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=steps, precise_y=steps,
                                         flipped=False))


def hold(mods):
    """Hold ``mods`` (pygame.KMOD_*) for the pointer from now on (0 lets go)."""
    pygame.key.set_mods(mods)


def cells(state):
    """Every (time, joint) set by a key, for comparing timelines."""
    t = state.timeline.timeline
    return sorted((round(t[i].time, 6), n) for i in range(len(t)) for n in t.resolved(i).names)

