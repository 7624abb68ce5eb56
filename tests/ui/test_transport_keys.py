"""The transport like a player's, through the real loop: frame stepping, the play range that
Play starts and stops in, the loop range a looping animation repeats, speeds from 0.25x to 4x."""

import pygame
import pytest

from robopose.ui.timeline.dope_state import FRAME_S

from .dope_support import drive, four_keys, key

ALT = pygame.KMOD_ALT


def test_alt_arrows_step_one_frame_and_pause():
    s = four_keys()
    seen, result = drive(s, [lambda: key(pygame.K_RIGHT, ALT), lambda: key(pygame.K_RIGHT, ALT),
                             lambda: key(pygame.K_LEFT, ALT), None])
    assert seen[2].timeline.playhead == pytest.approx(2 * FRAME_S)
    assert result.state.timeline.playhead == pytest.approx(FRAME_S)
    assert result.state.doc.pose == result.state.timeline.pose_at_playhead().clip(
        result.state.tree)


def _at(t):
    from robopose.ui.spine import apply
    from robopose.ui.timeline import commands as tc

    return lambda s: apply(s, tc.Scrub(t))


def test_play_runs_from_the_in_point_and_stops_at_the_out_point():
    from robopose.ui.spine import apply
    from robopose.ui.timeline import commands as tc

    s = four_keys()
    s = apply(s, tc.Scrub(1.0))
    frames = [lambda: key(pygame.K_i, ALT, "i")]
    seen, result = drive(s, [*frames, None])
    s = apply(result.state, tc.Scrub(2.0))
    seen, result = drive(s, [lambda: key(pygame.K_o, ALT, "o"), None])
    s = apply(result.state, tc.Scrub(0.2))  # outside the range: Play starts at the in point
    seen, result = drive(s, [lambda: key(pygame.K_g, 0, "g")] + [None] * 80)
    assert result.state.timeline.transport.play_range(3.0) == (1.0, 2.0)
    assert 1.0 <= seen[1].timeline.playhead < 1.05  # from the in point, not from 0.2 s
    assert result.state.timeline.playhead == 2.0 and not result.state.timeline.playback.playing


def test_a_looping_animation_repeats_the_loop_range():
    from robopose.ui.spine import apply
    from robopose.ui.timeline import commands as tc
    from robopose.ui.timeline import dope_commands as dk

    s = apply(four_keys(), tc.ToggleLoop())
    s = apply(apply(s, tc.Scrub(0.5)), dk.SetRangePoint(loop=True))
    s = apply(apply(s, tc.Scrub(1.0)), dk.SetRangePoint(loop=True, out=True))
    s = apply(s, tc.Scrub(0.5))
    seen, result = drive(s, [lambda: key(pygame.K_g, 0, "g")] + [None] * 90)
    times = [st.timeline.playhead for st in seen[2:]]
    assert all(0.5 - 1e-9 <= t < 1.0 for t in times) and max(times) > 0.95
    assert result.state.timeline.playback.playing
    _, cleared = drive(result.state, [lambda: key(pygame.K_x, ALT, "x"), None])
    assert cleared.state.timeline.transport.loop_range(3.0) == (0.0, 3.0)


def test_speed_steps_from_a_quarter_to_four_times():
    s = four_keys()
    slower = [lambda: key(pygame.K_LEFTBRACKET, 0, "[")] * 6
    faster = [lambda: key(pygame.K_RIGHTBRACKET, 0, "]")] * 10
    seen, result = drive(s, [*slower, *faster, None])
    assert seen[6].timeline.playback.speed == 0.25
    assert result.state.timeline.playback.speed == 4.0
