"""Selecting keys in the dope sheet through the real loop: click, Shift+click, box, a row's
name, folding a branch; selection is not an edit (no undo step)."""

import pygame

from .dope_support import drive, four_keys, key_xy, press, release, row_y, time_x


def test_click_selects_a_key_on_its_row_and_shift_click_adds_and_toggles():
    s = four_keys()
    x0, y0 = key_xy(s, 0, "joint2")
    x2, y2 = key_xy(s, 2, "joint3")
    seen, result = drive(s, [
        lambda: (press(x0, y0), release(x0, y0)),
        lambda: (press(x2, y2, 1), release(x2, y2)),
        None,
    ])
    assert seen[1].timeline.sheet.selection == {(0, "joint2")}
    assert seen[1].timeline.sheet.focused
    # a plain click on another key replaces the selection
    assert result.state.timeline.sheet.selection == {(2, "joint3")}
    assert result.state.timeline.undo == ()


def test_shift_click_adds_then_takes_out():
    s = four_keys()
    x0, y0 = key_xy(s, 0, "joint2")
    x2, y2 = key_xy(s, 2, "joint3")
    seen, result = drive(s, [
        lambda: (press(x0, y0), release(x0, y0)),
        lambda: (pygame.key.set_mods(pygame.KMOD_SHIFT), press(x2, y2), release(x2, y2)),
        lambda: (press(x0, y0), release(x0, y0)),
        None,
    ])
    assert seen[2].timeline.sheet.selection == {(0, "joint2"), (2, "joint3")}
    assert result.state.timeline.sheet.selection == {(2, "joint3")}


def test_the_summary_row_selects_a_whole_key_frame_and_a_partial_key_only_its_joint():
    s = four_keys()
    xs, ys = key_xy(s, 2)  # summary row
    xp, yp = key_xy(s, 1)
    seen, result = drive(s, [lambda: (press(xs, ys), release(xs, ys)),
                             lambda: (press(xp, yp), release(xp, yp)), None])
    names = s.timeline.timeline.resolved(2).names
    assert seen[1].timeline.sheet.selection == {(2, n) for n in names}
    assert result.state.timeline.sheet.selection == {(1, "joint1")}
    # the partial key has no mark on joint2's row: a click there selects nothing
    x, _y = key_xy(s, 1, "joint1")
    _, result = drive(s, [lambda: (press(x, row_y(s, "joint2")), release(x, row_y(s, "joint2"))),
                          None])
    assert result.state.timeline.sheet.selection == frozenset()


def test_a_box_on_empty_space_selects_the_keys_inside():
    s = four_keys()
    a = time_x(s, 0.5), row_y(s, "joint1") - 6
    b = time_x(s, 2.5), row_y(s, "joint2") + 6
    seen, result = drive(s, [
        lambda: press(*a),
        lambda: pygame.event.post(pygame.event.Event(pygame.MOUSEMOTION, pos=b, rel=(0, 0),
                                                     buttons=(1, 0, 0))),
        lambda: release(*b),
        None,
    ])
    assert result.state.timeline.sheet.selection == {(1, "joint1"), (2, "joint1"), (2, "joint2")}
    assert seen[2].timeline.sheet.drag is not None  # the box is drawn while dragging
    assert result.state.timeline.sheet.drag is None and result.state.timeline.undo == ()


def test_a_name_selects_its_row_and_the_triangle_folds_the_branch():
    from robopose.ui.timeline.dope_base import rows
    from robopose.ui.timeline.dope_panel import sheet_layout

    s = four_keys()
    lay = sheet_layout(s)
    y = row_y(s, "joint3")
    k = next(i for i, r in enumerate(rows(s.timeline)) if r.joint == "joint3")
    fold_x = lay.x + 8 + 12 * rows(s.timeline)[k].depth + 2
    seen, result = drive(s, [lambda: (press(lay.x + 100, y), release(lay.x + 100, y)),
                             lambda: (press(fold_x, y), release(fold_x, y)), None])
    assert seen[1].timeline.sheet.selection == {(0, "joint3"), (2, "joint3"), (3, "joint3")}
    folded = result.state.timeline
    assert "joint3" in folded.sheet.collapsed
    shown = [r.joint for r in rows(folded)]
    assert "joint4" not in shown and "gripper" not in shown
    row = next(r for r in rows(folded) if r.joint == "joint3")
    assert row.covers == ("joint3", "joint4", "gripper")
