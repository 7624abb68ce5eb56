"""An animation file's ``markers:`` (name → time [s]): load, refuse at the line, save in place,
keep files without markers as they were."""

from __future__ import annotations

import difflib
import shutil

import pytest

from robopose.config import load_arm
from robopose.config.animation_file import dump_animation, load_animation, parse_animation
from robopose.config.animation_save import save_animation
from robopose.config.source import Document
from robopose.errors import ConfigError
from robopose.motion import Marker
from tests.helpers import CONFIGS, ROOT

OMX = load_arm(CONFIGS / "openmanipulator_x.yaml")

FILE = """\
# a wave, written by hand
version: 2
arm: {arm}
markers:            # the beats the music gives
  up: 1.50          # arms up
  down: 3.0
poses:
  home: {{joint1: 0.0, joint2: -1.05, joint3: 0.35, joint4: 0.7}}
keyframes:
- time: 0.0
  pose: home
- time: 2.50        # the top
  pose: {{joint1: 0.6}}
"""

PLAIN = """\
# no markers yet
version: 1
arm: {arm}
poses:
  home: {{joint1: 0.0, joint2: -1.05}}   # home
keyframes:
- time: 0.0
  pose: home
- time: 2.50
  pose: {{joint1: 0.60}}
"""


def write(tmp_path, text: str = FILE):
    path = tmp_path / "wave.yaml"
    path.write_text(text.format(arm=CONFIGS / "openmanipulator_x.yaml"))
    return path


def changed_lines(before: str, after: str) -> list[str]:
    return [line for line in difflib.ndiff(before.splitlines(), after.splitlines())
            if line[:1] in "+-"]


def test_markers_load_in_time_order():
    text = "version: 2\narm: x.yaml\nmarkers: {late: 8.1, raise: 0.9, same: 0.9}\n"
    animation = parse_animation(Document(text, "a.yaml"), OMX)
    assert animation.markers == (Marker(0.9, "raise"), Marker(0.9, "same"), Marker(8.1, "late"))


def test_a_hand_written_file_loads_its_markers(tmp_path):
    animation = load_animation(write(tmp_path), OMX)
    assert animation.markers == (Marker(1.5, "up"), Marker(3.0, "down"))


BAD = [
    ("markers: {a: 1.0, a: 2.0}", 3, "markers: duplicate key 'a'"),
    ("markers: {a: -1.0}", 3, "markers.a: expected a number ≥ 0, got -1.0"),
    ("markers: {a: soon}", 3, "markers.a: expected a number, got 'soon'"),
    ("markers: {a: .nan}", 3, "markers.a: expected a finite number, got nan"),
    ("markers: {a: 2e7}", 3, "markers.a: expected a number ≤ 1e+07, got 20000000.0"),
    ("markers: {a: [1.0]}", 3, "markers.a: expected a number, got a list"),
    ("markers: [{time: 1.0, name: a}]", 3, "markers: expected a mapping of marker names to "
                                           "times [s], such as {raise: 0.9, lower: 8.1}, got a list"),
    ("markers: 1.5", 3, "markers: expected a mapping of marker names to times [s]"),
    ("markers:\n  a: 1.0\n  3: 2.0", 5, "markers[3]: keys here must be names, got 3"),
    ("markers: {'': 1.0}", 3, "markers.: a marker needs a name"),
]


@pytest.mark.parametrize(("entry", "line", "message"), BAD, ids=[m.split(":")[1].strip()[:30]
                                                                  for _, _, m in BAD])
def test_bad_markers_are_refused_at_their_line(entry, line, message):
    text = f"version: 2\narm: x.yaml\n{entry}\nkeyframes:\n- time: 0\n  pose: {{joint1: 0.0}}\n"
    with pytest.raises(ConfigError) as info:
        parse_animation(Document(text, "bad.yaml"), OMX)
    assert info.value.file == "bad.yaml" and info.value.line == line, str(info.value)
    assert str(info.value).startswith(f"bad.yaml:{line}: {message}"), str(info.value)


def test_a_version_1_file_with_markers_says_which_version_they_need():
    text = "version: 1\narm: x.yaml\nmarkers: {a: 1.0}\n"
    with pytest.raises(ConfigError, match=r"^a.yaml:3: markers: markers need version 2; this "
                                          r"file says version 1 \(write version: 2\)$"):
        parse_animation(Document(text, "a.yaml"), OMX)


def test_a_marker_added_to_a_hand_written_file_changes_its_line_alone(tmp_path):
    path = write(tmp_path)
    before = path.read_text()
    animation = load_animation(path, OMX)
    added = animation.with_markers((*animation.markers, Marker(2.25, "beat")))
    assert save_animation(added, path) == added
    after = path.read_text()
    assert changed_lines(before, after) == ["+   beat: 2.25"]
    assert "  up: 1.50          # arms up" in after and "- time: 2.50        # the top" in after
    assert load_animation(path, OMX) == added


def test_a_renamed_marker_keeps_its_time_as_written_and_a_deleted_one_its_neighbours(tmp_path):
    path = write(tmp_path)
    before = path.read_text()
    animation = load_animation(path, OMX)
    up, down = animation.markers
    renamed = animation.with_markers([up.renamed("arms_up"), down])
    save_animation(renamed, path)
    middle = path.read_text()
    assert changed_lines(before, middle) == ["-   up: 1.50          # arms up",
                                             "+   arms_up: 1.50          # arms up"]
    moved = renamed.with_markers([up.renamed("arms_up"), down.moved(3.5)])
    save_animation(moved, path)
    assert changed_lines(middle, path.read_text()) == ["-   down: 3.0", "+   down: 3.5"]
    gone = moved.with_markers([down.moved(3.5)])
    save_animation(gone, path)
    text = path.read_text()
    assert "arms_up" not in text and "markers:            # the beats the music gives" in text
    assert load_animation(path, OMX) == gone
    none = gone.with_markers([])
    save_animation(none, path)
    text = path.read_text()
    assert "markers:" not in text.replace("# the beats", "") and text.startswith(
        "# a wave, written by hand\nversion: 2\n")  # a version-2 file stays 2
    assert load_animation(path, OMX) == none


def test_a_file_without_markers_saves_byte_for_byte_and_stays_version_1(tmp_path):
    path = write(tmp_path, PLAIN)
    before = path.read_text()
    animation = load_animation(path, OMX)
    assert animation.markers == ()
    save_animation(animation.with_timeline(animation.timeline), path)
    assert path.read_text() == before
    save_animation(animation.with_markers([Marker(1.0, "beat")]), path)
    after = path.read_text()
    assert changed_lines(before, after) == ["- version: 1", "+ version: 2", "+ markers: {beat: 1.0}"]
    assert "  home: {joint1: 0.0, joint2: -1.05}   # home" in after


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("*.yaml")), ids=lambda p: p.name)
def test_the_examples_have_no_markers_and_save_as_they_are(path, tmp_path):
    (tmp_path / "examples").mkdir()
    shutil.copytree(CONFIGS, tmp_path / "configs")
    copy = shutil.copy(path, tmp_path / "examples" / path.name)
    animation = load_animation(copy)
    assert animation.markers == () and "markers" not in dump_animation(animation)
    save_animation(animation, copy)
    assert (tmp_path / "examples" / path.name).read_text() == path.read_text()


def test_a_new_file_writes_its_markers_on_one_line_in_time_order(tmp_path):
    animation = load_animation(write(tmp_path), OMX)
    fresh = tmp_path / "new.yaml"
    marked = animation.with_markers([*animation.markers, Marker(0.25, "go")])
    save_animation(marked, fresh)
    text = fresh.read_text()
    assert text.startswith("version: 2\n")
    assert "\nloop: 1\nmarkers: {go: 0.25, up: 1.5, down: 3.0}\nposes:\n" in text
    assert load_animation(fresh, OMX) == marked


@pytest.mark.parametrize("name", ["yes", "1.5", "null", "a: b", "#x", "über", " spaced "])
def test_any_marker_name_is_written_so_that_it_reads_back(name, tmp_path):
    animation = load_animation(write(tmp_path), OMX).with_markers([Marker(1.0, name)])
    fresh = tmp_path / "new.yaml"
    save_animation(animation, fresh)
    assert load_animation(fresh, OMX).markers == (Marker(1.0, name),)
    merged = write(tmp_path)  # into the hand-written file: merged in place
    save_animation(animation, merged)
    assert load_animation(merged, OMX).markers == (Marker(1.0, name),)
    assert "# the beats the music gives" in merged.read_text()
    assert not list(tmp_path.glob("*.bak"))  # merged, not written anew
