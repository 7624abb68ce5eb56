"""The dope sheet's time axis, its place in the window and its markers, through the real loop:
the wheel zooms about the pointer, Ctrl+wheel and a middle drag pan, J shows and hides the
sheet (the 3D view gives it room), markers are added, renamed, deleted and undone."""

from dataclasses import replace

import pygame
import pytest

from robopose.ui.timeline.dope_base import window

from .dope_support import drive, four_keys, key, move, press, release, time_x, wheel

CTRL = pygame.KMOD_CTRL


def _y(s):
    from robopose.ui.timeline.dope_panel import sheet_layout

    return sheet_layout(s).rows_y + 40


def test_the_wheel_zooms_about_the_pointer_and_ctrl_wheel_pans():
    s = four_keys()
    x = time_x(s, 2.0)
    seen, result = drive(s, [lambda: wheel(x, _y(s), 2.0),
                             lambda: (pygame.key.set_mods(CTRL), wheel(x, _y(s), -1.0)), None])
    _start0, span0 = window(s.timeline)
    start1, span1 = window(seen[1].timeline)
    assert span1 == pytest.approx(span0 * 0.64)
    assert time_x(seen[1], 2.0) == pytest.approx(x, abs=1.0)  # the time under the pointer stays
    start2, span2 = window(result.state.timeline)
    assert span2 == span1 and start2 == pytest.approx(start1 + 0.1 * span1)  # later
    assert result.state.timeline.undo == ()


def test_a_middle_drag_pans_the_time_axis():
    s = four_keys()
    x, y = time_x(s, 2.0), _y(s)
    _, result = drive(s, [lambda: press(x, y, 2), lambda: move(x - 100, y),
                          lambda: release(x - 100, y, 2), None])
    start, span = window(result.state.timeline)
    from robopose.ui.timeline.dope_panel import sheet_layout

    assert start == pytest.approx(100 / sheet_layout(s).axis_width * span)


def test_j_hides_and_shows_the_sheet_and_the_3d_view_takes_the_room():
    s = four_keys()
    seen, result = drive(s, [lambda: key(pygame.K_j, 0, "j"), lambda: key(pygame.K_j, 0, "j"),
                             None])
    assert s.layout.sheet_height > 0
    hidden = seen[1]
    assert hidden.layout.sheet_height == 0 and hidden.layout.viewport[3] > s.layout.viewport[3]
    assert result.state.layout == s.layout


def test_markers_are_added_renamed_by_double_click_deleted_and_undone():
    from robopose.ui.timeline.dope_panel import sheet_layout

    s = four_keys()
    lay = sheet_layout(s)
    ruler = lay.y + 8
    marker_y = lay.marker_y + 5
    x = time_x(s, 1.5)
    seen, result = drive(s, [
        lambda: (press(x, ruler), release(x, ruler)),  # the playhead to 1.5 s
        lambda: key(pygame.K_m, CTRL, "m"),
        lambda: (press(x, marker_y), release(x, marker_y), press(x, marker_y),
                 release(x, marker_y)),
        lambda: (key(pygame.K_BACKSPACE), key(pygame.K_BACKSPACE),
                 pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text="wave"))),
        lambda: key(pygame.K_RETURN),
        lambda: key(pygame.K_m, CTRL | pygame.KMOD_SHIFT, "M"),
        lambda: key(pygame.K_z, CTRL, "z"),
        lambda: key(pygame.K_z, CTRL, "z"),
        None,
    ])
    added = seen[2].timeline.markers
    assert len(added) == 1 and added[0].name == "m1" and added[0].time == pytest.approx(1.5,
                                                                                       abs=0.02)
    assert seen[3].entry is not None and seen[3].entry.text == "m1"  # prefilled
    assert seen[5].timeline.markers[0].name == "wave"
    assert seen[6].timeline.markers == ()
    assert seen[7].timeline.markers[0].name == "wave"  # the delete undone
    assert result.state.timeline.markers[0].name == "m1"  # and the rename
    assert result.state.timeline.timeline == s.timeline.timeline  # markers are not keys
    assert all(seen[k].timeline.dirty for k in (2, 5, 7))  # they are the animation's
    assert not seen[1].timeline.dirty and not seen[6].timeline.dirty  # none, as it was opened


def test_f8_renames_the_marker_nearest_the_playhead():
    s = four_keys()
    _seen, result = drive(s, [lambda: key(pygame.K_m, CTRL, "m"), lambda: key(pygame.K_F8),
                             lambda: (pygame.event.post(pygame.event.Event(
                                 pygame.TEXTINPUT, text="x")), key(pygame.K_RETURN)), None])
    assert result.state.timeline.markers[0].name == "m1x"


def test_a_rename_to_a_name_in_use_is_refused_and_changes_nothing():
    from robopose.ui.timeline.dope_panel import sheet_layout

    s = four_keys()
    ruler, x = sheet_layout(s).y + 8, time_x(s, 2.0)
    seen, result = drive(s, [
        lambda: key(pygame.K_m, CTRL, "m"),                        # m1 at 0 s
        lambda: (press(x, ruler), release(x, ruler)),
        lambda: key(pygame.K_m, CTRL, "m"),                        # m2 at 2 s
        lambda: key(pygame.K_F8),
        lambda: (key(pygame.K_BACKSPACE), pygame.event.post(
            pygame.event.Event(pygame.TEXTINPUT, text="1")), key(pygame.K_RETURN)),
        None,
    ])
    assert [m.name for m in seen[4].timeline.markers] == ["m1", "m2"]
    assert [m.name for m in result.state.timeline.markers] == ["m1", "m2"]
    assert "there is a marker named 'm1' already" in result.state.message
    assert result.state.timeline.undo == seen[4].timeline.undo  # no undo step


def test_ctrl_r_retimes_and_moves_the_markers_with_the_stretched_motion():
    from robopose.motion import Keyframe, Marker, PartialPose, Timeline
    from robopose.ui.timeline.state import initial_timeline

    s = four_keys()
    arm = s.timeline.arm
    tree = arm.tree
    keys = [Keyframe(0.0, PartialPose(tree, {"joint1": 0.0})),
            Keyframe(0.2, PartialPose(tree, {"joint1": 2.0})),   # far too fast for the servos
            Keyframe(2.2, PartialPose(tree, {"joint1": 2.1}))]
    animation = s.timeline.animation.with_timeline(Timeline(tree, keys)).with_markers(
        [Marker(0.2, "top"), Marker(0.1, "half"), Marker(2.2, "end")])
    s = replace(s, timeline=initial_timeline(arm, animation))
    assert s.timeline.report is not None and not s.timeline.report.ok
    _, result = drive(s, [lambda: key(pygame.K_r, CTRL, "r"), None])
    ts = result.state.timeline
    new = ts.timeline
    assert new[1].time > 0.2 and "retimed" in result.state.message
    at = {m.name: m.time for m in ts.markers}
    assert at["top"] == new[1].time and at["end"] == new[2].time  # on their keys still
    assert at["half"] == pytest.approx(new[1].time / 2)
