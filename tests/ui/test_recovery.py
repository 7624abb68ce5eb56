"""The recovery file round trip, with the real config writer and reader."""

from pathlib import Path

import pytest

from robopose.config import dump_arm, parse_arm
from robopose.config.animation_file import dump_animation, parse_animation
from robopose.config.source import Document as Source
from robopose.errors import ConfigError
from robopose.motion import Animation, Loop, Timeline
from robopose.ui.document import Target
from robopose.ui.editor import recovery
from tests.helpers import record_fsyncs


def parse(text):
    return parse_arm(Source(text, "<test>"))


def parse_anim(text, arm):
    return parse_animation(Source(text, "<test>"), arm)


def two_keys(tree, source=None):
    timeline = Timeline(tree).add_pose(0.0, tree.pose(waist=0.2)).add_pose(
        1.5, tree.pose(l_elbow=-0.4))
    return Animation(Path("figure.yaml"), timeline, Loop.infinite(), source=source)


def test_round_trip(figure_state, tmp_path):
    doc = figure_state.doc
    doc = doc.__class__(doc.arm, doc.tree.pose(waist=0.3, l_elbow=-0.5),
                        (Target("l_hand", (0.1, 0.2, 0.0), 2.0),))
    path = tmp_path / "sub" / "rec.yaml"
    recovery.write_atomic(path, recovery.encode(doc, dump_arm))
    back = recovery.decode(path.read_text(), parse)
    assert back.pose == doc.pose and back.targets == doc.targets
    assert back.tree == doc.tree and back.arm.poses == doc.arm.poses
    assert [p.name for p in path.parent.iterdir()] == ["rec.yaml"]  # no temporary left


def test_damaged_files_raise_config_errors():
    with pytest.raises(ConfigError, match="not a robopose recovery file"):
        recovery.decode("just text", parse)
    with pytest.raises(ConfigError, match="damaged"):
        recovery.decode("version: 1\n", parse)


def test_recovery_path(tmp_path):
    assert recovery.recovery_path(tmp_path / "arm.yaml", "x") == tmp_path / ".arm.recovery.yaml"
    assert recovery.recovery_path(None, "x").name == "x.recovery.yaml"


def test_an_unsaved_animation_round_trips_with_its_file(figure_state, tmp_path):
    doc = figure_state.doc
    animation = two_keys(doc.tree, source=tmp_path / "dance.yaml")
    text = recovery.encode(doc, dump_arm, animation, dump_animation)
    back = recovery.decode(text, parse)
    again = recovery.decode_animation(text, back.arm, parse_anim)
    assert again == animation and again.source == tmp_path / "dance.yaml"
    assert again.tree == back.tree
    never_saved = recovery.encode(doc, dump_arm, two_keys(doc.tree), dump_animation)
    assert recovery.decode_animation(never_saved, back.arm, parse_anim).source is None


def test_a_file_without_an_animation_still_reads(figure_state):
    doc = figure_state.doc
    text = recovery.encode(doc, dump_arm)  # the layout files had before animations were kept
    assert "animation" not in text
    assert recovery.decode(text, parse).pose == doc.pose
    assert recovery.decode_animation(text, doc.arm, parse_anim) is None


def test_a_damaged_animation_is_a_config_error(figure_state):
    doc = figure_state.doc
    text = recovery.encode(doc, dump_arm, two_keys(doc.tree), dump_animation)
    broken = text.replace("keyframes:", "keyframes: 7\n  was:")
    assert broken != text
    assert recovery.decode(broken, parse).pose == doc.pose  # the document is still there
    with pytest.raises(ConfigError, match="damaged animation"):
        recovery.decode_animation(broken, doc.arm, parse_anim)


def test_the_recovery_file_is_fsynced_and_written_through_a_link(figure_state, tmp_path, monkeypatch):
    synced = record_fsyncs(monkeypatch)
    target = tmp_path / "kept" / "rec.yaml"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "rec.yaml"
    link.symlink_to(target)
    recovery.write_atomic(link, recovery.encode(figure_state.doc, dump_arm))
    assert synced == [False, True]  # the data, then the rename in the folder
    assert link.is_symlink() and recovery.decode(target.read_text(), parse).pose == figure_state.doc.pose


def test_a_hostile_or_non_finite_recovery_file_is_a_located_config_error(figure_state):
    text = recovery.encode(figure_state.doc, dump_arm)
    name = figure_state.doc.tree.names[0]
    nan = text.replace(f"\npose:\n  {name}: ", f"\npose:\n  {name}: .nan #", 1)
    assert nan != text
    with pytest.raises(ConfigError, match=r"^rec\.yaml: damaged recovery file: .*finite"):
        recovery.decode(nan, parse, "rec.yaml")
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 10)}]\n" for i in range(8))
    with pytest.raises(ConfigError, match=r"^rec\.yaml:\d+: YAML: more than"):
        recovery.decode(bomb, parse, "rec.yaml")
    with pytest.raises(ConfigError, match=r"^rec\.yaml:1: YAML: nested more than"):
        recovery.decode_animation("{a: " * 5000 + "}" * 5000, figure_state.doc.arm, parse_anim,
                                  "rec.yaml")
