"""The pose library as a list the mouse works, through the editor's real loop: a click selects
a pose, a double-click or the Apply button applies it, a drag onto the timeline strip (or the
dope sheet's time axis) keys it at the drop time, a right-click opens its menu (apply, apply
mirrored, key, rename, delete); each edit is one undo step, and redo puts it back."""

import pygame

from robopose.ui.chrome import layout as cl
from robopose.ui.editor.library import Home, entries
from robopose.ui.timeline.dope_base import window
from robopose.ui.timeline.dope_panel import sheet_layout
from robopose.ui.timeline.layout import StripLayout

from .chrome_support import (
    QUIET,
    apply_at,
    click,
    drive,
    figure,
    key,
    move,
    pose_row,
    press,
    release,
)


def index_of(state, name, home):
    return next(k for k, e in enumerate(entries(state)) if e.name == name and e.home is home)


def test_a_click_selects_a_pose_and_says_where_it_lives():
    state, runtime = figure()
    k = index_of(state, "arms_up", Home.ANIMATION)
    x, y = pose_row(state, k)
    _, last = drive(state, runtime, [lambda: click(x, y), None])
    runtime.close()
    assert last.library_index == k and last.doc == state.doc
    assert entries(last)[k].home is Home.ANIMATION


def test_a_double_click_applies_the_pose_as_one_undo_step_and_redo_puts_it_back():
    state, runtime = figure()
    k = index_of(state, "arms_up", Home.ANIMATION)
    x, y = pose_row(state, k)
    seen, last = drive(state, runtime, [
        lambda: click(x, y), lambda: click(x, y),  # two clicks 1/30 s apart: a double-click
        *[None] * QUIET,
        lambda: key(pygame.K_z, pygame.KMOD_CTRL), None,
        lambda: key(pygame.K_y, pygame.KMOD_CTRL), None,
    ])
    runtime.close()
    applied, undone = seen[2], seen[15]
    assert applied.doc.pose["l_shoulder"] == -0.9 and len(applied.history.undo) == 1
    assert undone.doc.pose == state.doc.pose
    assert last.doc.pose == applied.doc.pose  # redone


def test_two_slow_clicks_only_select():
    state, runtime = figure()
    k = index_of(state, "arms_up", Home.ANIMATION)
    x, y = pose_row(state, k)
    _, last = drive(state, runtime, [lambda: click(x, y), *[None] * QUIET,
                                     lambda: click(x, y), None])
    runtime.close()
    assert last.library_index == k and last.doc.pose == state.doc.pose


def test_the_apply_button_applies_the_selected_pose():
    state, runtime = figure()
    k = index_of(state, "sway_left", Home.ANIMATION)
    x, y = pose_row(state, k)
    ax, ay = apply_at(state)
    _, last = drive(state, runtime, [lambda: click(x, y), *[None] * QUIET,
                                     lambda: click(ax, ay), None])
    runtime.close()
    assert last.doc.pose["waist"] == 0.25 and last.message == "applied sway_left"


def test_a_drag_onto_the_strip_keys_the_pose_at_the_drop_time():
    state, runtime = figure()
    k = index_of(state, "sway_right", Home.ANIMATION)
    x, y = pose_row(state, k)
    strip = StripLayout(*state.layout.strip)
    t = 5.0
    span = state.timeline.span()
    dx, dy = strip.time_to_x(t, span), strip.lane_mid
    keys = len(state.timeline.timeline)
    seen, last = drive(state, runtime, [
        lambda: press(x, y),
        lambda: move(x - 30, y - 20, (1, 0, 0)),
        lambda: move(dx, dy, (1, 0, 0)),
        lambda: release(dx, dy),
        None,
        lambda: key(pygame.K_z, pygame.KMOD_CTRL), None,
        lambda: key(pygame.K_y, pygame.KMOD_CTRL), None,
    ])
    runtime.close()
    dragging, dropped = seen[3], seen[5]
    assert dragging.chrome.library_drag is not None and dragging.chrome.library_drag.moved
    assert dropped.chrome.library_drag is None
    timeline = dropped.timeline.timeline
    assert len(timeline) == keys + 1
    new = [timeline[i].time for i in range(len(timeline)) if timeline[i].pose == "sway_right"]
    assert min(abs(time - t) for time in new) < 0.02  # at the drop time, by its name
    assert len(seen[7].timeline.timeline) == keys  # undone
    assert last.timeline.animation == dropped.timeline.animation  # redone


def test_a_drag_let_go_off_the_strip_keys_nothing():
    state, runtime = figure()
    k = index_of(state, "sway_right", Home.ANIMATION)
    x, y = pose_row(state, k)
    vx, vy, vw, _ = state.layout.viewport
    _, last = drive(state, runtime, [lambda: press(x, y), lambda: move(vx + vw / 2, vy + 100),
                                     lambda: release(vx + vw / 2, vy + 100), None])
    runtime.close()
    assert last.timeline.animation == state.timeline.animation
    assert last.camera == state.camera and last.chrome.library_drag is None


def context(state, runtime, name, home, label, after=()):
    """Right-click pose ``name``, then click ``label`` in its menu."""
    k = index_of(state, name, home)
    x, y = pose_row(state, k)
    _, state = drive(state, runtime, [lambda: click(x, y, 3), None])
    assert state.chrome.context is not None and state.library_index == k
    rows = cl.context_rects(state, state.chrome.context.x, state.chrome.context.y)
    rx, ry, _, rh = rows[cl.CONTEXT_ENTRIES.index(label)]
    return drive(state, runtime, [lambda: (move(rx + 20, ry + rh / 2),
                                           click(rx + 20, ry + rh / 2)), *after, None])


def test_apply_mirrored_from_the_context_menu_is_one_undo_step():
    state, runtime = figure()
    seen, last = context(state, runtime, "sway_left", Home.ANIMATION, "Apply mirrored",
                         after=[None, lambda: key(pygame.K_z, pygame.KMOD_CTRL), None])
    runtime.close()
    mirrored = seen[1]
    assert mirrored.chrome.context is None
    assert mirrored.message == "applied sway_left mirrored"
    assert len(mirrored.history.undo) == 1
    # the mirror map pairs the arms only: sway_left's waist and neck stay as they are
    expected = mirrored.doc.arm.mirrored(entries(mirrored)[mirrored.library_index]
                                         .over(state.doc.pose).clip(state.tree))
    assert mirrored.doc.pose == expected.clip(state.tree)
    assert last.doc.pose == state.doc.pose


def test_rename_from_the_context_menu_asks_for_the_name_prefilled():
    state, runtime = figure()
    seen, last = context(state, runtime, "home", Home.CONFIG, "Rename...",
                         after=[lambda: post_text("_2"), lambda: key(pygame.K_RETURN), None,
                                lambda: key(pygame.K_z, pygame.KMOD_CTRL), None,
                                lambda: key(pygame.K_y, pygame.KMOD_CTRL)])
    runtime.close()
    assert seen[1].entry is not None and seen[1].entry.text == "home"
    assert [n for n, _ in seen[4].library] == ["home_2"]
    assert [n for n, _ in seen[6].library] == ["home"]  # undone
    assert [n for n, _ in last.library] == ["home_2"]  # redone


def post_text(text):
    pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


def test_delete_from_the_context_menu_asks_and_undo_brings_it_back():
    state, runtime = figure()
    seen, last = context(state, runtime, "home", Home.CONFIG, "Delete",
                         after=[lambda: key(pygame.K_y, text="y"), None,
                                lambda: key(pygame.K_z, pygame.KMOD_CTRL)])
    runtime.close()
    assert seen[1].question is not None
    assert [n for n, _ in seen[3].library] == []
    assert [n for n, _ in last.library] == ["home"]


def test_key_at_the_playhead_from_the_context_menu_keys_the_pose_by_name():
    state, runtime = figure()
    assert state.timeline.playhead == 0.0  # on key frame 0: it gets the pose
    seen, last = context(state, runtime, "arms_wide", Home.ANIMATION, "Key at the playhead",
                         after=[None, lambda: key(pygame.K_z, pygame.KMOD_CTRL)])
    runtime.close()
    timeline = seen[1].timeline.timeline
    at = [timeline[i] for i in range(len(timeline)) if timeline[i].time == 0.0]
    assert [key.pose for key in at] == ["arms_wide"]  # by its name, as Shift+I keys it
    assert last.timeline.animation == state.timeline.animation  # one undo step


def test_a_click_outside_the_context_menu_closes_it_and_does_nothing_else():
    state, runtime = figure()
    x, y = pose_row(state, 0)
    vx, vy, vw, vh = state.layout.viewport
    seen, last = drive(state, runtime, [lambda: click(x, y, 3), None,
                                        lambda: click(vx + vw / 2, vy + vh / 2), None])
    runtime.close()
    assert seen[1].chrome.context is not None
    assert last.chrome.context is None and last.doc == state.doc and last.drag is None


def test_the_wheel_over_the_list_steps_through_the_poses():
    state, runtime = figure()
    x, y = pose_row(state, 0)
    _, last = drive(state, runtime, [lambda: move(x, y),
                                     lambda: pygame.event.post(pygame.event.Event(
                                         pygame.MOUSEWHEEL, x=0, y=-1, precise_y=-1.0)), None])
    runtime.close()
    assert last.library_index == 1


def test_a_drag_onto_the_dope_sheet_keys_the_pose_at_the_time_under_the_pointer():
    state, runtime = figure()
    assert state.layout.sheet_height > 0  # the sheet shows with an animation open
    sheet = sheet_layout(state)
    start, span = window(state.timeline)
    t = 6.0
    dx, dy = sheet.time_to_x(t, start, span), sheet.rows_y + 30
    k = index_of(state, "sway_right", Home.ANIMATION)
    x, y = pose_row(state, k)
    seen, last = drive(state, runtime, [lambda: press(x, y), lambda: move(dx, dy, (1, 0, 0)),
                                        lambda: release(dx, dy), None,
                                        lambda: key(pygame.K_z, pygame.KMOD_CTRL), None])
    runtime.close()
    dropped = seen[3].timeline.timeline
    times = [dropped[i].time for i in range(len(dropped)) if dropped[i].pose == "sway_right"]
    assert min(abs(time - t) for time in times) < 0.03
    assert last.timeline.animation == state.timeline.animation  # one undo step


def test_esc_during_a_drag_lets_the_pose_go_and_the_drop_keys_nothing():
    state, runtime = figure()
    strip = StripLayout(*state.layout.strip)
    dx, dy = strip.time_to_x(5.0, state.timeline.span()), strip.lane_mid
    x, y = pose_row(state, index_of(state, "sway_right", Home.ANIMATION))
    seen, last = drive(state, runtime, [lambda: press(x, y), lambda: move(dx, dy, (1, 0, 0)),
                                        lambda: key(pygame.K_ESCAPE), lambda: release(dx, dy),
                                        None])
    runtime.close()
    assert seen[2].chrome.library_drag is not None and seen[3].chrome.library_drag is None
    assert last.timeline.animation == state.timeline.animation and "STOP" in seen[3].message
