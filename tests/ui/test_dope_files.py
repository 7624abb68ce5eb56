"""A save after dope sheet edits keeps every key: a file is loaded, its keys moved, split, pasted
and deleted through the real loop, saved with Ctrl+E, and loaded again."""

from dataclasses import replace

import pygame

from robopose.cli.edit_panels import AnimationFiles as Files
from robopose.config.animation_file import load_animation
from robopose.config.animation_save import save_animation
from robopose.ui.runner import Runner
from robopose.ui.state import initial_state
from robopose.ui.timeline.state import initial_timeline

from .dope_support import drive, four_keys, key, key_xy, move, press, release, settled, time_x

CTRL = pygame.KMOD_CTRL


def test_load_edit_in_the_dope_sheet_save_and_load_keeps_every_key(tmp_path):
    built = four_keys()
    arm = built.timeline.arm
    path = tmp_path / "wave.yaml"
    save_animation(replace(built.timeline.animation, arm_path=arm.source), path)
    animation = load_animation(path, arm)
    s = settled(replace(initial_state(arm),
                        timeline=initial_timeline(arm, animation, path=path, arm_file=arm.source)))
    split = key_xy(s, 2, "joint2")
    whole = key_xy(s, 3)
    partial = key_xy(s, 1, "joint1")
    ruler = (time_x(s, 0.5), built.layout.sheet[1] + 8)
    frames = [
        lambda: press(*split), lambda: move(time_x(s, 2.5), split[1]),
        lambda: release(time_x(s, 2.5), split[1]),            # joint2 out of the key at 2 s
        lambda: press(*whole), lambda: move(whole[0] + 20, whole[1]),
        lambda: release(whole[0] + 20, whole[1]),              # the key at 3 s, later
        lambda: (press(*partial), release(*partial)),
        lambda: key(pygame.K_c, CTRL, "c"),
        lambda: (press(*ruler), release(*ruler)),
        lambda: key(pygame.K_v, CTRL, "v"),                    # joint1's key pasted at 0.5 s
        lambda: key(pygame.K_e, CTRL, "e"),                    # save
        None, None,
    ]
    _, result = drive(s, frames, runner=Runner(animations=Files()))
    edited = result.state.timeline
    assert not edited.dirty, result.state.message
    again = load_animation(path, arm)
    assert again.timeline == edited.timeline
    assert len(again.timeline) == 6 and again.timeline.resolved(1).names == ("joint1",)


MARKED = """\
# four keys and two beats, written by hand
version: 2
arm: {arm}
markers: {{start: 0.50, end: 2.75}}   # the beats
keyframes:
- time: 0.0
  pose: {{joint1: 0.0, joint2: 0.0}}
- time: 1.0
  pose: {{joint1: 0.5}}
- time: 2.0
  pose: {{joint1: 0.2, joint2: 0.2}}
- time: 3.0
  pose: {{joint1: -0.2, joint2: -0.2}}
"""


def _typed(text):
    pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


def test_markers_open_with_the_file_are_edited_saved_with_ctrl_e_and_load_again(tmp_path):
    arm = four_keys().timeline.arm
    path = tmp_path / "beats.yaml"
    path.write_text(MARKED.format(arm=arm.source))
    runner = Runner(animations=Files())
    empty = replace(initial_state(arm), timeline=initial_timeline(arm, arm_file=arm.source))
    _, opened = drive(empty, [lambda: key(pygame.K_o, CTRL, "o"), lambda: _typed(str(path)),
                              lambda: key(pygame.K_RETURN), None, None], runner=runner)
    s = settled(opened.state)
    assert [(m.name, m.time) for m in s.timeline.markers] == [("start", 0.5), ("end", 2.75)]
    assert not s.timeline.dirty
    ruler = s.layout.sheet[1] + 8
    at_1_5, near_end = time_x(s, 1.5), time_x(s, 2.7)
    seen, result = drive(s, [
        lambda: (press(at_1_5, ruler), release(at_1_5, ruler)),    # the playhead to 1.5 s
        lambda: key(pygame.K_m, CTRL, "m"),                        # m1 there
        lambda: key(pygame.K_F8),
        lambda: (key(pygame.K_BACKSPACE), key(pygame.K_BACKSPACE), _typed("wave")),
        lambda: key(pygame.K_RETURN),                              # m1 is wave now
        lambda: (press(near_end, ruler), release(near_end, ruler)),
        lambda: key(pygame.K_m, CTRL | pygame.KMOD_SHIFT, "M"),    # end goes
        lambda: key(pygame.K_e, CTRL, "e"),                        # save
        None, None,
    ], runner=runner)
    assert seen[2].timeline.dirty  # a marker added is an unsaved change
    edited = result.state.timeline
    assert not edited.dirty, result.state.message
    names = [(m.name, round(m.time, 1)) for m in edited.markers]
    assert names == [("start", 0.5), ("wave", 1.5)]
    text = path.read_text()
    assert text.startswith("# four keys and two beats, written by hand\n")
    assert "start: 0.50" in text and "# the beats" in text and "end" not in text
    again = load_animation(path, arm)
    assert again.markers == edited.markers and again.timeline == edited.timeline
    _, fresh = drive(result.state, [lambda: key(pygame.K_n, CTRL | pygame.KMOD_SHIFT, "N"),
                                    None], runner=runner)
    assert fresh.state.timeline.markers == () and fresh.state.timeline.path is None


def test_undoing_a_marker_edit_after_a_save_makes_the_animation_unsaved_again(tmp_path):
    arm = four_keys().timeline.arm
    path = tmp_path / "beats.yaml"
    path.write_text(MARKED.format(arm=arm.source))
    animation = load_animation(path, arm)
    s = settled(replace(initial_state(arm),
                        timeline=initial_timeline(arm, animation, path=path, arm_file=arm.source)))
    seen, result = drive(s, [lambda: key(pygame.K_m, CTRL | pygame.KMOD_SHIFT, "M"),
                             lambda: key(pygame.K_e, CTRL, "e"), None, None,
                             lambda: key(pygame.K_z, CTRL, "z"), None],
                         runner=Runner(animations=Files()))
    assert [m.name for m in seen[1].timeline.markers] == ["end"]  # start, nearest 0 s, went
    assert not seen[4].timeline.dirty
    assert result.state.timeline.dirty and len(result.state.timeline.markers) == 2
    assert [m.name for m in load_animation(path, arm).markers] == ["end"]
