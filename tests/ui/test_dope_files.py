"""A save after dope sheet edits keeps every key: a file is loaded, its keys moved, split, pasted
and deleted through the real loop, saved with Ctrl+E, and loaded again."""

from dataclasses import replace

import pygame

from robopose.config.animation_file import load_animation
from robopose.config.animation_save import save_animation
from robopose.ui.runner import Runner
from robopose.ui.state import initial_state
from robopose.ui.timeline.state import initial_timeline

from .dope_support import drive, four_keys, key, key_xy, move, press, release, settled, time_x

CTRL = pygame.KMOD_CTRL


class Files:
    def load_animation(self, path, arm):
        return load_animation(path, arm)

    def save_animation(self, animation, path):
        return save_animation(animation, path)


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
