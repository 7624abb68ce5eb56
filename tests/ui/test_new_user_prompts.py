"""A new user's first prompts, through the editor's real loop: the key that opens a prompt is
not typed into it, whichever key and prompt it is."""

import pygame
import pytest

from robopose.ui.spine import apply

from .loop_support import drive


def key(k, text="", mod=0):
    """What SDL sends for a key press: KEYDOWN, then TEXTINPUT when the key makes text."""
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))
    if text:
        pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


def typed(text):
    pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


def test_p_then_a_name_saves_the_name_and_r_renames_it(figure_state):
    seen, result = drive(figure_state, [
        lambda: key(pygame.K_p, "p"),
        lambda: (typed("r"), typed("each")),
        lambda: key(pygame.K_RETURN),
        lambda: key(pygame.K_r, "r"),
        lambda: (typed("_2"), key(pygame.K_RETURN)),
    ])
    assert seen[1].entry is not None and seen[1].entry.text == ""
    assert "reach" in [n for n, _ in seen[3].library]
    assert seen[4].entry is not None and seen[4].entry.text == "reach"  # prefilled, no 'r'
    names = [n for n, _ in result.state.library]
    assert "reach_2" in names and "preach" not in names and "reach" not in names


# Every key that opens a prompt (with its modifiers and the text SDL makes for it).
PROMPT_KEYS = [
    (pygame.K_p, 0, "p"), (pygame.K_r, 0, "r"), (pygame.K_RETURN, 0, ""),
    (pygame.K_F2, 0, ""), (pygame.K_F3, 0, ""), (pygame.K_F4, 0, ""), (pygame.K_F5, 0, ""),
    (pygame.K_F6, 0, ""), (pygame.K_F7, 0, ""), (pygame.K_w, pygame.KMOD_ALT, "w"),
    (pygame.K_o, pygame.KMOD_CTRL, "o"), (pygame.K_e, pygame.KMOD_CTRL | pygame.KMOD_SHIFT, "E"),
    (pygame.K_r, pygame.KMOD_CTRL | pygame.KMOD_SHIFT, "R"),
]


@pytest.mark.parametrize("k, mod, text", PROMPT_KEYS,
                         ids=[f"{pygame.key.name(k)}+{m}" for k, m, _ in PROMPT_KEYS])
def test_no_key_that_opens_a_prompt_is_typed_into_it(figure_state, k, mod, text):
    from robopose.ui import commands as c

    # a library pose to rename, a target to weigh, a key frame to hold
    s = apply(figure_state, c.DoubleClick(300, 300))
    s = apply(s, c.BeginEntry(c.EntryPurpose.POSE_NAME))
    for ch in "lean":
        s = apply(s, c.EntryInput(ch))
    s = apply(s, c.EntryCommit())
    quiet, _ = drive(s, [lambda: key(k, "", mod)])  # the same key without its text
    assert quiet[1].entry is not None, "this key should open a prompt"
    seen, _ = drive(s, [lambda: key(k, text, mod)])
    assert seen[1].entry == quiet[1].entry


def test_text_typed_after_the_opening_key_still_arrives(figure_state):
    seen, _ = drive(figure_state, [
        lambda: (key(pygame.K_p, "p"), typed("p")),  # the name itself starts with the key
    ])
    assert seen[1].entry.text == "p"
