"""The menus through the editor's real loop: a click on a title opens its menu, the pointer
moving along the bar opens the others, a click on an entry does what its key does (the states
compared), a disabled entry does nothing, Esc and a click outside close the menu."""

import pygame
import pytest

from robopose.ui import commands as c
from robopose.ui.chrome import layout as cl
from robopose.ui.chrome.menus import MENUS
from robopose.ui.spine import apply

from .chrome_support import QUIET, click, drive, entry, figure, key, move, title


def menu_index(name):
    return [m.title for m in MENUS].index(name)


def test_a_click_opens_a_menu_and_the_pointer_along_the_bar_opens_the_next():
    state, runtime = figure()
    fx, fy = title(state, "File")
    ex, ey = title(state, "Edit")
    seen, last = drive(state, runtime, [
        lambda: (move(fx, fy), click(fx, fy)),
        lambda: move(ex, ey),
        None,
        lambda: click(ex, ey),  # the open menu's title again closes it
    ])
    assert seen[1].chrome.open_menu == menu_index("File")
    assert seen[3].chrome.open_menu == menu_index("Edit")
    assert last.chrome.open_menu is None


def test_esc_closes_the_menu_and_still_stops_the_arm():
    state, runtime = figure()
    x, y = title(state, "Pose")
    seen, last = drive(state, runtime, [lambda: click(x, y), lambda: key(pygame.K_ESCAPE)])
    assert seen[1].chrome.open_menu == menu_index("Pose")
    assert last.chrome.open_menu is None
    assert "STOP" in last.message


def test_a_click_outside_closes_the_menu_and_does_nothing_else():
    state, runtime = figure()
    x, y = title(state, "View")
    vx, vy, vw, vh = state.layout.viewport
    seen, last = drive(state, runtime, [
        lambda: click(x, y),
        None,
        lambda: click(vx + vw / 2, vy + vh / 2 + 40),  # on the 3D view: no orbit, no pick
        None,
    ])
    assert seen[1].chrome.open_menu == menu_index("View")
    assert last.chrome.open_menu is None
    assert last.camera == state.camera and last.doc == state.doc and last.drag is None


def run_entry(menu, label, before=()):
    """The state after choosing ``menu`` > ``label`` with the mouse (after ``before`` frames)."""
    state, runtime = figure()
    tx, ty = title(state, menu)
    frames = [*before, lambda: click(tx, ty), *[None] * QUIET]
    seen, _ = drive(state, runtime, frames)
    ex, ey = entry(seen[-1], menu, label)
    seen, last = drive(seen[-1], runtime, [lambda: (move(ex, ey), click(ex, ey)), None])
    runtime.close()
    return seen[1], last


def run_key(k, mod=0, before=()):
    state, runtime = figure()
    _, last = drive(state, runtime, [*before, lambda: key(k, mod), None])
    runtime.close()
    return last


def same(a, b):
    """The parts of two states an action changes: the document, the animation and playhead,
    the history, the selection, the camera, the toggles."""
    return (a.doc == b.doc and a.timeline.animation == b.timeline.animation
            and a.timeline.playhead == b.timeline.playhead and a.history == b.history
            and a.timeline.undo == b.timeline.undo and a.library_index == b.library_index
            and a.camera == b.camera and a.avoid == b.avoid and a.help == b.help
            and a.side == b.side and a.timeline.playback == b.timeline.playback)


# Turn the fourth joint (a left arm's) by 10°, so the pose is not its own mirror image.
LOPSIDED = [lambda: key(pygame.K_TAB), lambda: key(pygame.K_TAB), lambda: key(pygame.K_TAB),
            lambda: key(pygame.K_RIGHT, pygame.KMOD_SHIFT)]


def test_mirror_pose_from_the_menu_is_the_m_key():
    during, by_menu = run_entry("Pose", "Mirror pose", before=LOPSIDED)
    assert during.chrome.open_menu is None  # the click closed the menu
    by_key = run_key(pygame.K_m, before=LOPSIDED)
    assert by_menu.message == "mirrored" and by_menu.doc.pose != by_menu.history.undo[-1].pose
    assert same(by_menu, by_key)


def test_key_from_pose_from_the_menu_is_the_i_key_and_the_edit_menu_undoes_and_redoes_it():
    end = [lambda: key(pygame.K_HOME), *LOPSIDED]  # key frame 0 gets the lopsided pose
    _, by_menu = run_entry("Timeline", "Key from pose", before=end)
    by_key = run_key(pygame.K_i, before=end)
    assert same(by_menu, by_key)
    state, runtime = figure()
    _, state = drive(state, runtime, [*end, None])
    animations = [state.timeline.animation]
    for menu, label in (("Timeline", "Key from pose"), ("Edit", "Undo"), ("Edit", "Redo")):
        tx, ty = title(state, menu)
        _, state = drive(state, runtime, [lambda tx=tx, ty=ty: click(tx, ty), None])
        ex, ey = entry(state, menu, label)
        _, state = drive(state, runtime, [lambda ex=ex, ey=ey: click(ex, ey), *[None] * QUIET])
        animations.append(state.timeline.animation)
    runtime.close()
    start, keyed, undone, redone = animations
    assert keyed != start and undone == start and redone == keyed


def test_view_and_toggle_entries_match_their_keys():
    for menu, label, k, mod in (("View", "Top", pygame.K_3, 0),
                                ("Pose", "Avoid collisions", pygame.K_c, 0),
                                ("Timeline", "Loop", pygame.K_g, pygame.KMOD_SHIFT),
                                ("Pose", "Next library pose", pygame.K_l, 0),
                                ("Edit", "Nudge joint +10°", pygame.K_RIGHT, pygame.KMOD_SHIFT)):
        _, by_menu = run_entry(menu, label)
        assert same(by_menu, run_key(k, mod)), label


def test_a_disabled_entry_does_nothing_and_the_menu_stays_open():
    state, runtime = figure()
    assert not state.history.undo and not state.timeline.undo
    tx, ty = title(state, "Edit")
    seen, _ = drive(state, runtime, [lambda: click(tx, ty), None])
    ex, ey = entry(seen[-1], "Edit", "Undo")
    seen, last = drive(seen[-1], runtime, [lambda: click(ex, ey), None])
    assert last.chrome.open_menu == menu_index("Edit")
    assert last.doc == state.doc and last.message == seen[0].message


def test_an_entry_that_opens_a_prompt_opens_it_without_typing_into_it():
    _, last = run_entry("Pose", "Save pose as...")
    assert last.entry is not None and last.entry.text == ""


def test_the_menu_rows_fit_the_window_and_a_smaller_one():
    state, runtime = figure()
    runtime.close()
    for size in ((1280, 800), (1024, 640)):
        s = apply(state, c.Resize(*size))
        for k in range(len(MENUS)):
            x, y, w, h = cl.menu_rect(s, k)
            assert x >= 0 and x + w <= s.layout.width and y + h <= s.layout.height, (size, k)


def test_a_key_while_a_menu_is_open_closes_it_and_does_what_it_does():
    state, runtime = figure()
    x, y = title(state, "View")
    seen, last = drive(state, runtime, [lambda: click(x, y), *LOPSIDED[:3],
                                        lambda: key(pygame.K_m), None])
    runtime.close()
    assert seen[1].chrome.open_menu == menu_index("View")
    assert seen[2].chrome.open_menu is None  # the first Tab closed it (and selected a joint)
    assert last.message == "mirrored"


@pytest.mark.parametrize("menu, label", [("Pose", "Mirror pose"), ("Timeline", "Key from pose"),
                                         ("Structure", "Add child joint"),
                                         ("Pose", "Apply library pose")])
def test_undo_and_redo_take_a_menu_edit_back_and_forth(menu, label):
    state, runtime = figure()
    _, start = drive(state, runtime, [*LOPSIDED, lambda: key(pygame.K_l), None])
    tx, ty = title(start, menu)
    _, opened = drive(start, runtime, [lambda: click(tx, ty), None])
    ex, ey = entry(opened, menu, label)
    seen, last = drive(opened, runtime, [lambda: click(ex, ey), None,
                                         lambda: key(pygame.K_z, pygame.KMOD_CTRL), None,
                                         lambda: key(pygame.K_y, pygame.KMOD_CTRL), None])
    runtime.close()
    done, undone = seen[2], seen[4]

    def edited(s):
        return s.doc, s.timeline.animation

    assert edited(done) != edited(start), label
    assert edited(undone) == edited(start), label
    assert edited(last) == edited(done), label


def test_the_arrow_keys_move_through_a_menu_and_enter_runs_the_lit_entry():
    state, runtime = figure()
    x, y = title(state, "View")
    down, up = (lambda: key(pygame.K_DOWN)), (lambda: key(pygame.K_UP))
    seen, last = drive(state, runtime, [
        lambda: click(x, y), down, down, down, up, down,  # Front, Side, Top, Side, Top
        lambda: key(pygame.K_RIGHT), lambda: key(pygame.K_LEFT),  # Timeline, back to View
        down, down, down, lambda: key(pygame.K_RETURN), None,
    ])
    runtime.close()
    assert [s.chrome.highlight for s in seen[2:7]] == [0, 1, 2, 1, 2]
    assert seen[7].chrome.open_menu == menu_index("Timeline") and seen[7].chrome.highlight is None
    assert seen[8].chrome.open_menu == menu_index("View")
    assert last.chrome.open_menu is None
    assert same(last, run_key(pygame.K_3))  # Top, as its key


def test_the_arrow_keys_skip_what_cannot_act_and_enter_with_nothing_lit_does_nothing():
    state, runtime = figure()
    x, y = title(state, "Edit")
    seen, last = drive(state, runtime, [lambda: click(x, y), lambda: key(pygame.K_RETURN),
                                        lambda: key(pygame.K_DOWN), None])
    runtime.close()
    assert seen[2].chrome.open_menu == menu_index("Edit")  # Enter with nothing lit
    entries = MENUS[menu_index("Edit")].entries
    assert entries[last.chrome.highlight].label == "Copy pose"  # Undo and Redo cannot act yet
