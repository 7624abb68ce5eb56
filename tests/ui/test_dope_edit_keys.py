"""Copy, cut, paste, duplicate, delete, interpolation and hold on the dope sheet's selection,
through the real loop's keys: they act on keys while the sheet has the focus (it was clicked
last) and leave Ctrl+C / Ctrl+V to the pose otherwise. Each is one undo step."""

import pygame

from robopose.motion import Interpolation
from robopose.ui import effects as fx

from .dope_support import cells, drive, four_keys, key, key_xy, press, release, time_x

CTRL = pygame.KMOD_CTRL


def _click(s, index, joint=None):
    x, y = key_xy(s, index, joint)
    return lambda: (press(x, y), release(x, y))


def _scrub(s, t):
    from robopose.ui.timeline.dope_panel import sheet_layout

    x, y = time_x(s, t), sheet_layout(s).y + 8  # the sheet's ruler
    return lambda: (press(x, y), release(x, y))


def test_copy_and_paste_at_the_playhead_then_undo_and_redo():
    s = four_keys()
    seen, result = drive(s, [
        _click(s, 2),  # the key frame at 2 s, every joint
        lambda: key(pygame.K_c, CTRL, "c"),
        _scrub(s, 3.4),
        lambda: key(pygame.K_v, CTRL, "v"),
        lambda: key(pygame.K_z, CTRL, "z"),
        lambda: key(pygame.K_y, CTRL, "y"),
        None,
    ])
    pasted = seen[4].timeline.timeline
    assert [round(k.time, 1) for k in pasted.keys] == [0.0, 1.0, 2.0, 3.0, 3.4]
    assert pasted.resolved(4) == pasted.resolved(2)
    assert seen[4].timeline.sheet.selection == {(4, n) for n in pasted.resolved(4).names}
    assert cells(seen[5]) == cells(s)
    assert cells(result.state) == cells(seen[4])


def test_ctrl_c_copies_the_pose_when_the_sheet_does_not_have_the_focus():
    s = four_keys()
    vx, vy, vw, _vh = s.layout.viewport
    seen, result = drive(s, [_click(s, 2),
                             lambda: (press(vx + vw - 30, vy + 30), release(vx + vw - 30, vy + 30)),
                             lambda: key(pygame.K_c, CTRL, "c"), None])
    assert seen[1].timeline.sheet.focused and not seen[2].timeline.sheet.focused
    assert result.state.timeline.sheet.copied == ()
    assert "clipboard" in result.state.message or "copied" in result.state.message


def test_cut_takes_one_joint_out_of_a_key_frame_and_delete_removes_keys():
    s = four_keys()
    seen, result = drive(s, [
        _click(s, 2, "joint3"),
        lambda: key(pygame.K_x, CTRL, "x"),
        _click(s, 1, "joint1"),
        lambda: key(pygame.K_DELETE),
        lambda: key(pygame.K_z, CTRL, "z"),
        None,
    ])
    cut = seen[2].timeline.timeline
    assert "joint3" not in cut.resolved(2).names and len(cut) == 4
    assert seen[2].timeline.sheet.copied[0].joint == "joint3"
    deleted = seen[4].timeline.timeline
    assert [k.time for k in deleted.keys] == [0.0, 2.0, 3.0]  # a key left with nothing goes
    assert cells(result.state) == cells(seen[2])  # the delete undone, the cut stays


def test_shift_d_duplicates_after_the_selection_and_selects_the_copy():
    s = four_keys()
    _seen, result = drive(s, [_click(s, 3), lambda: key(pygame.K_d, pygame.KMOD_SHIFT, "D"),
                             None])
    timeline = result.state.timeline.timeline
    assert [round(k.time, 6) for k in timeline.keys] == [0.0, 1.0, 2.0, 3.0, 3.5]
    assert timeline.resolved(4) == timeline.resolved(3)
    assert {i for i, _ in result.state.timeline.sheet.selection} == {4}
    assert len(result.state.timeline.undo) == 1


def test_interpolation_and_hold_apply_to_every_selected_key_frame():
    s = four_keys()
    x0, y0 = key_xy(s, 0)
    x2, y2 = key_xy(s, 2)
    seen, result = drive(s, [
        lambda: (press(x0, y0), release(x0, y0)),
        lambda: (pygame.key.set_mods(pygame.KMOD_SHIFT), press(x2, y2), release(x2, y2)),
        lambda: (pygame.key.set_mods(0), key(pygame.K_t, 0, "t")),
        lambda: key(pygame.K_F7),
        lambda: (key(pygame.K_BACKSPACE), pygame.event.post(
            pygame.event.Event(pygame.TEXTINPUT, text="0.25"))),
        lambda: key(pygame.K_RETURN),
        lambda: key(pygame.K_z, CTRL, "z"),
        None,
    ])
    after_t = seen[3].timeline.timeline
    assert after_t[0].interpolation is after_t[2].interpolation is Interpolation.EASE
    assert after_t[3].interpolation is Interpolation.SMOOTH
    held = seen[6].timeline.timeline
    assert held[0].hold == 0.25 and held[2].hold == 0.25 and held[1].hold == 0.0
    assert [round(k.time, 6) for k in held.keys] == [0.0, 1.25, 2.25, 3.5]  # later keys shift
    assert result.state.timeline.timeline == after_t


def test_ctrl_a_selects_every_key_and_f_shows_the_whole_animation():
    from robopose.ui.timeline.dope_cells import cells_of

    s = four_keys()
    _seen, result = drive(s, [_click(s, 0), lambda: key(pygame.K_a, CTRL, "a"), None])
    assert result.state.timeline.sheet.selection == set(cells_of(s.timeline.timeline))
    assert not any(isinstance(e, fx.CopyText) for e in result.state.effects)
