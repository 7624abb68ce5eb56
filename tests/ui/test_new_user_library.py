"""One pose library, through the editor's real loop: the side panel lists the arm config's
poses and the animation's own, each with where it lives; an animation pose can be selected,
applied and keyed (by its name), and a config pose as before."""


import pygame

from robopose.ui.editor.library import Home, entries, selected
from tests.helpers import ROOT

from .chrome_support import drive, figure
from .loop_support import key

DANCE = ROOT / "examples" / "branching_dance.yaml"


def test_the_library_lists_both_homes_config_first():
    state, _ = figure()
    listed = [(e.name, e.home) for e in entries(state)]
    assert listed[0] == ("home", Home.CONFIG)
    animation = [n for n, h in listed if h is Home.ANIMATION]
    assert animation == list(state.timeline.timeline.library)
    assert ("home", Home.ANIMATION) in listed and ("arms_up", Home.ANIMATION) in listed


def test_an_animation_pose_is_selected_applied_and_keyed_by_name():
    state, runtime = figure()
    index = [(e.name, e.home) for e in entries(state)].index(("arms_up", Home.ANIMATION))
    presses = [lambda: key(pygame.K_l, "l") for _ in range(index)]
    seen, out = drive(state, runtime, [
        *presses,
        lambda: key(pygame.K_a, "a"),
        lambda: key(pygame.K_PERIOD, "."),  # to the next key frame: I puts the pose there
        lambda: key(pygame.K_i, "i", pygame.KMOD_SHIFT),
        None,
    ])
    chosen = selected(seen[index])
    assert chosen is not None and (chosen.name, chosen.home) == ("arms_up", Home.ANIMATION)
    assert "arms_up (animation)" in seen[index].message
    applied = seen[index + 1].doc.pose
    for joint, value in state.timeline.timeline.library["arms_up"].items():
        assert abs(applied[joint] - value) < 1e-12
    time = seen[index + 3].timeline.playhead
    keyed = [k for k in out.timeline.timeline.keys if abs(k.time - time) < 1e-9]
    assert keyed and keyed[0].pose == "arms_up"  # a reference into the animation's library
    assert set(out.timeline.timeline.library) == set(state.timeline.timeline.library)


def test_a_config_pose_is_still_keyed_and_renamed(figure_state):
    seen, out = drive(figure_state, None, [
        lambda: key(pygame.K_i, "i", pygame.KMOD_SHIFT),
        lambda: key(pygame.K_r, "r"),
        lambda: (key(pygame.K_BACKSPACE), key(pygame.K_RETURN)),
    ])
    assert any(k.pose == "wave" for k in seen[1].timeline.timeline.keys)
    assert [n for n, _ in out.library] == ["wav"]


def test_rename_and_delete_of_an_animation_pose_say_where_it_lives():
    state, runtime = figure()
    index = [(e.name, e.home) for e in entries(state)].index(("sway_left", Home.ANIMATION))
    seen, out = drive(state, runtime, [
        *[lambda: key(pygame.K_l, "l") for _ in range(index)],
        lambda: key(pygame.K_r, "r"),
        lambda: key(pygame.K_x, "x"),
    ])
    assert seen[index + 1].entry is None and "lives in the animation" in seen[index + 1].message
    assert out.question is None and "lives in the animation" in out.message
    assert "sway_left" in out.timeline.timeline.library
