"""Moving keys in the dope sheet by dragging, through the real loop: the selection follows the
pointer snapped to 1/30 s frames or onto another key's time, Alt turns snapping off, a key
moved off a key frame forms its own, and the whole drag is one undo step (Ctrl+Z, Ctrl+Y)."""

import pygame
import pytest

from robopose.ui.timeline.dope_state import FRAME_S

from .dope_support import cells, drive, four_keys, key, key_xy, move, press, release, time_x


def _drag(s, start, to, mods=0):
    return [lambda: press(*start),
            lambda: (pygame.key.set_mods(mods), move(to[0], start[1])),
            lambda: release(to[0], start[1])]


def test_a_whole_key_frame_dragged_lands_on_a_frame_and_undo_redo_take_it_back():
    s = four_keys()
    start = key_xy(s, 2)  # the summary row: every joint of the key at 2 s
    to = (time_x(s, 2.0) + 0.61 * (time_x(s, 1.0) - time_x(s, 0.0)) * 0.5, start[1])
    frames = [*_drag(s, start, to), lambda: key(pygame.K_z, pygame.KMOD_CTRL, "z"),
              lambda: key(pygame.K_y, pygame.KMOD_CTRL, "y"), None]
    seen, result = drive(s, frames)
    moved = seen[3].timeline
    t = moved.timeline[2].time
    assert t == pytest.approx(round(t / FRAME_S) * FRAME_S) and 2.25 < t < 2.4
    assert moved.timeline[2].pose == s.timeline.timeline[2].pose  # the same key, retimed
    assert len(moved.undo) == 1  # the whole drag, one step
    assert cells(seen[4]) == cells(s)  # undone
    assert cells(result.state) == cells(seen[3])  # redone


def test_alt_turns_snapping_off():
    s = four_keys()
    start = key_xy(s, 2)
    dx = 0.37 * (time_x(s, 1.0) - time_x(s, 0.0))  # not a whole number of frames
    _, snapped = drive(s, [*_drag(s, start, (start[0] + dx, 0)), None])
    _, free = drive(s, [*_drag(s, start, (start[0] + dx, 0), pygame.KMOD_ALT), None])
    t_snapped, t_free = snapped.state.timeline.timeline[2].time, free.state.timeline.timeline[2].time
    assert t_snapped == pytest.approx(round(t_snapped / FRAME_S) * FRAME_S)
    assert t_free != pytest.approx(round(t_free / FRAME_S) * FRAME_S, abs=1e-4)
    assert abs(t_free - t_snapped) < FRAME_S


def test_a_key_near_another_keys_time_snaps_onto_it_and_joins_that_key_frame():
    s = four_keys()
    start = key_xy(s, 1, "joint1")  # the partial key at 1 s
    near = time_x(s, 2.0) - 3  # 3 px short of the key at 2 s
    _, result = drive(s, [*_drag(s, start, (near, 0)), None])
    timeline = result.state.timeline.timeline
    assert [k.time for k in timeline.keys] == [0.0, 2.0, 3.0]
    assert timeline.resolved(1)["joint1"] == 0.5  # its value wins in the key it joined
    assert timeline.resolved(1)["joint2"] == 0.2


def test_one_joint_dragged_out_of_a_key_frame_forms_a_key_of_its_own():
    s = four_keys()
    start = key_xy(s, 2, "joint2")
    to = time_x(s, 2.5)
    _, result = drive(s, [*_drag(s, start, (to, 0)), None])
    timeline = result.state.timeline.timeline
    times = [k.time for k in timeline.keys]
    assert len(times) == 5 and 2.45 < times[3] < 2.55
    assert timeline.resolved(3).names == ("joint2",)
    assert "joint2" not in timeline.resolved(2).names and "joint1" in timeline.resolved(2).names
    assert result.state.timeline.sheet.selection == {(3, "joint2")}


def test_a_drag_that_would_overlap_a_hold_leaves_the_keys_and_says_why():
    from dataclasses import replace

    s = four_keys()
    ts = s.timeline
    held = ts.animation.with_timeline(ts.timeline.set_hold(2, 0.8))
    s = replace(s, timeline=replace(ts, animation=held, saved=held))
    start = key_xy(s, 3)
    _, result = drive(s, [*_drag(s, start, (time_x(s, 2.5), 0)), None])
    assert cells(result.state) == cells(s) and "hold" in result.state.message
