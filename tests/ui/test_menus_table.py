"""The menus cover the keys: every key line of the help overlay and every key the window
answers has a menu entry (or repeats one, or is a mouse action), and every entry's chord makes
what the key makes."""

import itertools
import re

import pygame
import pytest

from robopose.ui.chrome.menu_table import Chord, route_key
from robopose.ui.chrome.menus import KEY_ALIASES, MENUS, POINTER_ONLY, TOOLBAR
from robopose.ui.panel import Key
from robopose.ui.panels import HELP, PANELS
from robopose.ui.timeline.menu import TIMELINE_MENU

from .chrome_support import figure

ENTRIES = [e for menu in MENUS for e in menu.items]
KEYED = [e for e in ENTRIES if e.chord is not None]
HELP_LINES = HELP  # every panel's lines, as the help overlay lists them
WORDS = {"/", "or", "the", "STOP", "button", "(+Shift)"}  # the help's prose, not keys


def named(keys_text):
    """The chords an entry's key text names: "Delete, X (dope sheet)" -> Delete, X."""
    return [k.strip() for k in keys_text.split(" (")[0].split(", ") if k.strip()]


BY_KEYS = {chord: e for e in ENTRIES for chord in named(e.keys)}


def chords_in(keys_text):
    """The chords a help line names: "P, L / Shift+L, A" -> P, L, Shift+L, A."""
    out = []
    for token in keys_text.split():
        token = token if token == "," else token.rstrip(",")
        if token in WORDS or re.fullmatch(r"[a-z][a-z']*", token):
            continue  # prose: keys are written capitalised (or are punctuation)
        if "/" in token:  # "Alt+Shift+I/O": Alt+Shift+I, Alt+Shift+O
            head, _, tail = token.rpartition("+")
            out += [f"{head}+{name}" for name in tail.split("/")]
        else:
            out.append(token)
    if "(+Shift)" in keys_text:  # "Left, Right (+Shift)": the shifted ones too
        out += ["Shift+" + t for t in list(out)]
    return out


@pytest.mark.parametrize("keys_text, what", HELP_LINES, ids=[k for k, _ in HELP_LINES])
def test_every_key_in_the_help_has_a_menu_entry_or_is_a_pointer_action(keys_text, what):
    if keys_text in POINTER_ONLY:
        return
    chords = chords_in(keys_text)
    assert chords, f"{keys_text!r} names no key: list it as a mouse action"
    for chord in chords:
        shown = KEY_ALIASES.get(chord, chord)
        assert shown in BY_KEYS, f"{chord!r} of help line {keys_text!r} has no menu entry"


def test_the_pointer_only_lines_are_help_lines():
    assert {k for k, _ in HELP_LINES} >= POINTER_ONLY


def test_each_chord_has_one_entry_and_the_toolbar_is_made_of_entries():
    assert len({e.keys for e in KEYED}) == len(KEYED)
    assert not {e.keys for e in KEYED} & {e.keys for e in ENTRIES if e.chord is None}
    assert all(entry in ENTRIES for _, entry in TOOLBAR)


CANDIDATES = [
    *range(pygame.K_a, pygame.K_z + 1), *range(pygame.K_0, pygame.K_9 + 1),
    *(getattr(pygame, f"K_F{n}") for n in range(1, 13)),
    pygame.K_SPACE, pygame.K_RETURN, pygame.K_KP_ENTER, pygame.K_ESCAPE, pygame.K_TAB,
    pygame.K_DELETE, pygame.K_BACKSPACE, pygame.K_INSERT, pygame.K_HOME, pygame.K_END,
    pygame.K_LEFT, pygame.K_RIGHT, pygame.K_UP, pygame.K_DOWN, pygame.K_COMMA,
    pygame.K_PERIOD, pygame.K_LEFTBRACKET, pygame.K_RIGHTBRACKET,
]
MODS = [(False, False, False), (False, True, False), (True, False, False), (True, True, False),
        (False, False, True)]


@pytest.fixture(scope="module")
def state():
    s, runtime = figure()
    runtime.close()
    return s


def test_every_key_the_window_answers_has_a_menu_entry(state):
    missing = []
    for code, (ctrl, shift, alt) in itertools.product(CANDIDATES, MODS):
        made = route_key(PANELS, Key(code, ctrl, shift, alt), state)
        fewer = {Chord(code, ctrl), Chord(code)} - {Chord(code, ctrl, shift, alt)}
        if not made or any(made == route_key(PANELS, f.as_key(), state) for f in fewer):
            continue  # nothing, or a modifier the key ignores
        text = Chord(code, ctrl, shift, alt).text
        if KEY_ALIASES.get(text, text) not in BY_KEYS:
            missing.append(text)
    assert missing == []


@pytest.mark.parametrize("entry", KEYED, ids=[e.label for e in KEYED])
def test_an_entry_makes_the_commands_its_key_makes(state, entry):
    chord = entry.chord
    expected = route_key(PANELS, Key(chord.key, chord.ctrl, chord.shift, chord.alt), state)
    assert expected, f"{entry.keys} does nothing in the window"
    if entry.enabled(state):
        assert entry.commands(state, PANELS) == expected
    else:
        assert entry.commands(state, PANELS) == []


def test_the_menus_keys_read_as_the_help_writes_them():
    assert BY_KEYS["Ctrl+Shift+E"].label == "Save animation as..."
    assert BY_KEYS["Shift+Space"].label == "Solve"
    assert BY_KEYS[","].label == "Previous key"
    assert BY_KEYS["Alt+W"].label == "Type weight..."


def test_the_dope_sheet_menu_holds_the_dope_sheets_table():
    timeline = next(m for m in MENUS if m.title == "Dope sheet")
    labels = {e.label for e in timeline.items}
    assert {label for label, keys, _ in TIMELINE_MENU if keys not in ("[", "]")} <= labels


def test_an_entry_from_the_dope_sheets_table_makes_its_command(state):
    timeline = next(m for m in MENUS if m.title == "Dope sheet")
    sheet = next(e for e in timeline.items if e.label == "Dope sheet")
    assert sheet.commands(state, PANELS) == route_key(PANELS, Key(pygame.K_j), state)
