"""The toolbar through the editor's real loop: each button does what its key does (the states
compared), a disabled one does nothing, undo and redo take a button's edit back and forth, and
a button's tooltip shows once the pointer has rested on it for the delay, on the loop's clock."""

import pygame

from robopose.ui.chrome import layout as cl
from robopose.ui.chrome.draw import tool_tip
from robopose.ui.chrome.state import TOOLTIP_DELAY_S
from robopose.ui.view import draw_editor

from .chrome_support import (
    QUIET,
    click,
    drive,
    figure,
    key,
    move,
    pose_row,
    post,
    press,
    release,
    tool,
)
from .test_menus_loop import LOPSIDED, same


def with_target(state, runtime):
    """A target placed by a double-click in the view, short of where the arm reaches now."""
    vx, vy, vw, vh = state.layout.viewport
    x, y = vx + vw * 0.62, vy + vh * 0.3
    _, state = drive(state, runtime, [lambda: (click(x, y), click(x, y)), *[None] * QUIET])
    assert len(state.doc.targets) == 1
    return state


def by_button(label, setup=None, before=()):
    state, runtime = figure()
    if setup is not None:
        state = setup(state, runtime)
    _, state = drive(state, runtime, [*before, None])
    x, y = tool(state, label)
    _, last = drive(state, runtime, [lambda: click(x, y), None])
    runtime.close()
    return last


def by_key(k, mod=0, setup=None, before=()):
    state, runtime = figure()
    if setup is not None:
        state = setup(state, runtime)
    _, state = drive(state, runtime, [*before, None])
    _, last = drive(state, runtime, [lambda: key(k, mod), None])
    runtime.close()
    return last


def test_step_and_solve_are_space_and_shift_space():
    step = by_button("Step", with_target)
    assert step.doc.pose != step.history.undo[-1].pose
    assert same(step, by_key(pygame.K_SPACE, setup=with_target))
    solve = by_button("Solve", with_target)
    assert same(solve, by_key(pygame.K_SPACE, pygame.KMOD_SHIFT, setup=with_target))


def test_key_play_and_help_are_i_g_and_h():
    keyed = by_button("Key", before=LOPSIDED)
    assert same(keyed, by_key(pygame.K_i, before=LOPSIDED))
    assert keyed.timeline.animation != figure()[0].timeline.animation
    played = by_button("Play")
    assert played.timeline.playback.playing
    assert same(played, by_key(pygame.K_g))
    assert by_button("Help").help


def test_undo_and_redo_buttons_take_a_nudge_back_and_forth():
    state, runtime = figure()
    _, state = drive(state, runtime, [*LOPSIDED, None])
    nudged = state.doc.pose
    ux, uy = tool(state, "Undo")
    rx, ry = tool(state, "Redo")
    seen, last = drive(state, runtime, [lambda: click(ux, uy), *[None] * QUIET,
                                        lambda: click(rx, ry), None])
    runtime.close()
    assert seen[2].doc.pose != nudged and last.doc.pose == nudged


def test_a_disabled_button_does_nothing():
    state, runtime = figure()
    assert not state.hardware.connected
    x, y = tool(state, "Live")
    _, last = drive(state, runtime, [lambda: click(x, y), None])
    runtime.close()
    assert not last.hardware.live and last.camera == state.camera and last.drag is None


def test_a_press_beside_the_buttons_still_orbits_the_view():
    state, runtime = figure()
    rects = cl.tool_rects(state)
    x, y = rects[-1][0] + rects[-1][2] + 40, rects[-1][1] + 10
    _, last = drive(state, runtime, [lambda: press(x, y), lambda: move(x + 60, y + 20),
                                     lambda: release(x + 60, y + 20), None])
    runtime.close()
    assert last.camera != state.camera


def test_the_tooltip_shows_after_the_pointer_rests_and_not_before():
    state, runtime = figure()
    x, y = tool(state, "Solve")
    frames_per_s = 30  # the test clock moves 1/60 s per call, two calls a frame
    wait = int(TOOLTIP_DELAY_S * frames_per_s)
    seen, _ = drive(state, runtime, [lambda: move(x, y), *[None] * (wait + 3),
                                     lambda: move(x + 3, y), None, None])
    runtime.close()
    early, due, moved = seen[wait - 3], seen[wait + 3], seen[wait + 5]
    assert not early.chrome.rested
    assert due.chrome.rested
    text, _ = tool_tip(due, cl.tool_rects(due))
    assert text == "Solve (Shift+Space)"
    assert not moved.chrome.rested  # it moved: the delay starts again
    live = tool_tip(state, cl.tool_rects(state))
    assert live is None  # no pointer yet: no tooltip


def test_a_disabled_buttons_tooltip_says_so():
    state, runtime = figure()
    x, y = tool(state, "Live")
    _, last = drive(state, runtime, [lambda: move(x, y), *[None] * 30])
    runtime.close()
    text, _ = tool_tip(last, cl.tool_rects(last))
    assert last.chrome.rested and text == "Live (Ctrl+L): not now"


def test_a_shift_drag_begun_in_the_view_pans_across_the_toolbar_and_presses_no_button():
    state, runtime = figure()
    vx, vy, vw, vh = state.layout.viewport
    x0, y0 = vx + vw / 2, vy + vh / 2
    sx, sy = tool(state, "Play")

    def shift(down):
        post(pygame.KEYDOWN if down else pygame.KEYUP, key=pygame.K_LSHIFT,
             mod=pygame.KMOD_SHIFT if down else 0, unicode="")

    seen, last = drive(state, runtime, [lambda: shift(True), lambda: press(x0, y0),
                                        lambda: move(sx, sy, (1, 0, 0)),
                                        lambda: release(sx, sy), lambda: shift(False), None])
    runtime.close()
    assert seen[3].drag is not None and seen[3].drag.kind.value == "pan"
    assert last.camera != state.camera and last.drag is None
    assert not last.timeline.playback.playing  # the release over Play did not press it


def _drawn(state):
    surface = pygame.Surface((state.layout.width, state.layout.height))
    draw_editor(surface, state)
    return surface


def _differs(a, b, rect):
    x, y, w, h = (int(v) for v in rect)
    return any(a.get_at((i, j)) != b.get_at((i, j))
               for i in range(x, x + w, 3) for j in range(y, y + h, 3))


def test_the_tooltips_are_drawn_once_due_by_a_button_and_by_a_library_pose():
    pygame.font.init()
    for where in ("button", "pose"):
        state, runtime = figure()
        x, y = tool(state, "Key") if where == "button" else pose_row(state, 2)
        seen, _ = drive(state, runtime, [lambda x=x, y=y: move(x, y), *[None] * 30])
        runtime.close()
        early, due = seen[2], seen[-1]
        assert not early.chrome.rested and due.chrome.rested
        # the box goes just under the pointer (a pose's to its left, the panel being narrow)
        box = (x - 30, y + 14, 60, 24) if where == "button" else (x - 400, y + 14, 300, 24)
        assert _differs(_drawn(early), _drawn(due), box), where
