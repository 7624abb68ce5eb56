"""Saving into a file the user wrote keeps what they wrote: every bundled arm config and
animation, loaded and saved with no change and with each kind of change the editor, a
structure edit, calibration or a retime makes."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
import yaml

from robopose.config import load_arm, parse_arm, save_arm
from robopose.config.animation_file import (
    animation_to_data,
    dump_animation,
    load_animation,
    parse_animation,
)
from robopose.config.animation_save import save_animation
from robopose.config.arm_dump import arm_to_data, dump_arm
from robopose.config.source import Document
from robopose.config.yaml_text import YamlText
from robopose.model import Arm
from robopose.motion import Animation, Loop, Timeline
from robopose.ui.editor import structure

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted(p for p in (ROOT / "configs").glob("*.yaml") if not p.name.startswith("."))
ANIMATIONS = sorted(p for p in (ROOT / "examples").glob("*.yaml") if not p.name.startswith("."))
_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """A copy of configs/ and examples/ side by side, so relative paths still resolve."""
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    return tmp_path


def comment_lines(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if line.lstrip().startswith("#")]


def _numbers(text: str, renames: dict[str, str]) -> dict[tuple, tuple[Any, str]]:
    """Every number in a YAML text by its key path (list items with a name by name, renamed
    keys under their new name): its value and its text."""
    doc = YamlText(text)
    out: dict[tuple, tuple[Any, str]] = {}

    def walk(node: yaml.Node, path: tuple) -> None:
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                name = doc.value(key)
                walk(value, (*path, renames.get(name, name)))
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                data = doc.value(item)
                label = data.get("name") if isinstance(data, dict) else None
                walk(item, (*path, renames.get(label, label) if isinstance(label, str) else i))
        elif node.tag in _NUMBER_TAGS:
            out[path] = (doc.value(node), text[node.start_mark.index:node.end_mark.index])

    assert doc.root is not None
    walk(doc.root, ())
    return out


def assert_kept(before: str, after: str, renames: dict[str, str] | None = None) -> None:
    """Every comment line is still there, in order, and every number whose value did not
    change is written as it was, byte for byte."""
    assert comment_lines(before) == comment_lines(after)
    old, new = _numbers(before, renames or {}), _numbers(after, {})
    for path, (value, text) in old.items():
        if path in new and new[path][0] == value:
            assert new[path][1] == text, f"{path}: {text!r} became {new[path][1]!r}"


def _ids(paths: list[Path]) -> list[str]:
    return [p.name for p in paths]


# -- unchanged ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", _ids(CONFIGS))
def test_an_unchanged_arm_saves_byte_for_byte(tree: Path, name: str) -> None:
    path = tree / "configs" / name
    before = path.read_bytes()
    save_arm(load_arm(path), path)
    assert path.read_bytes() == before
    assert not list(path.parent.glob("*.bak"))


@pytest.mark.parametrize("name", _ids(ANIMATIONS))
def test_an_unchanged_animation_saves_byte_for_byte(tree: Path, name: str) -> None:
    path = tree / "examples" / name
    before = path.read_bytes()
    save_animation(load_animation(path), path)
    assert path.read_bytes() == before


# -- arms, changed ------------------------------------------------------------------------------


def _first_pose_changed(arm: Arm) -> Arm:
    if not arm.poses:
        return replace(arm, poses=(("home", arm.tree.zero_pose().replace({arm.tree.names[0]: 0.125})),))
    (name, pose), *rest = arm.poses
    return replace(arm, poses=((name, pose.replace({arm.tree.names[0]: 0.125})), *rest))


def _limit_changed(arm: Arm) -> Arm:
    """One joint's lower limit raised, as far as its named poses allow."""
    joint = next(j for j in arm.tree.joints if j.movable and j.mimic is None)
    lowest = min((pose[joint.name] for _, pose in arm.poses), default=joint.upper)
    lower = min(joint.lower + 0.25 * (joint.upper - joint.lower), lowest)
    return replace(arm, tree=arm.tree.replace_joint(joint.name, lower=lower))


def _offset_changed(arm: Arm) -> Arm:
    if not arm.servos:
        return arm
    return replace(arm, servos=(replace(arm.servos[0], offset=0.0125), *arm.servos[1:]))


def _pose_added(arm: Arm) -> Arm:
    return replace(arm, poses=(*arm.poses, ("wave", arm.tree.zero_pose().replace(
        {arm.tree.names[0]: 0.25}))))


def _pose_removed(arm: Arm) -> Arm:
    return replace(arm, poses=arm.poses[1:])


def _renamed(arm: Arm) -> Arm:
    return structure.rename_joint(arm, arm.tree.names[1], "renamed_joint")


def _joint_added(arm: Arm) -> Arm:
    return structure.add_child(arm, arm.tree.names[-1])[0]


def _joint_removed(arm: Arm) -> Arm:
    parents = {j.parent for j in arm.tree.joints}
    leaf = next(n for n in reversed(arm.tree.names) if n not in parents
                and not any(j.mimic is not None and j.mimic.joint == n for j in arm.tree.joints))
    return structure.remove_joint(arm, leaf)[0]


ARM_CHANGES: dict[str, Callable[[Arm], Arm]] = {
    "pose value": _first_pose_changed, "limit": _limit_changed, "servo offset": _offset_changed,
    "new pose": _pose_added, "removed pose": _pose_removed, "renamed joint": _renamed,
    "added joint": _joint_added, "removed joint": _joint_removed,
}


def in_force(arm: Arm) -> dict:
    """The arm's data with its limits in force (not as a file writes them)."""
    return arm_to_data(replace(arm, written_limits=()))


def _loads_as(path: Path, text: str, model_text: str) -> None:
    """``text`` at ``path`` loads as the arm the fresh dump ``model_text`` loads as."""
    back = parse_arm(Document(text, str(path)), path.parent)
    wanted = parse_arm(Document(model_text, str(path)), path.parent)
    assert in_force(back) == in_force(wanted)


@pytest.mark.parametrize("change", list(ARM_CHANGES))
@pytest.mark.parametrize("name", _ids(CONFIGS))
def test_a_changed_arm_keeps_comments_and_untouched_numbers(tree: Path, name: str,
                                                            change: str) -> None:
    path = tree / "configs" / name
    before = path.read_text()
    arm = load_arm(path)
    changed = ARM_CHANGES[change](arm)
    save_arm(changed, path)
    after = path.read_text()
    renames = {arm.tree.names[1]: "renamed_joint"} if change == "renamed joint" else {}
    assert_kept(before, after, renames)
    _loads_as(path, after, dump_arm(changed))
    assert not list(path.parent.glob("*.bak"))  # merged, not rewritten
    if change in ("pose value", "servo offset", "new pose"):
        assert len(after.splitlines()) - len(before.splitlines()) <= 1


def test_a_renamed_joint_is_renamed_in_place(tree: Path) -> None:
    path = tree / "configs" / "openmanipulator_x.yaml"
    before = path.read_text()
    save_arm(structure.rename_joint(load_arm(path), "joint2", "shoulder"), path)
    after = path.read_text()
    wanted = [line if line.lstrip().startswith("#") else line.replace("joint2", "shoulder")
              for line in before.splitlines()]
    assert after.splitlines() == wanted  # its entry, parent references, servo, poses, pairs
    assert len(after.splitlines()) == len(before.splitlines())


# -- the bug as reported: 27 lines with comments, limits narrowed by the servos ------------------

REPORTED = """\
# My three-link arm, built from XL330s.
version: 1
name: My arm
joints:
  # the base turns all the way round
  - {name: base, axis: [0, 0, 1], limits: [-3.14159, 3.14159]}
  - {name: shoulder, parent: base, axis: [0, 1, 0], xyz: [0, 0, 0.05], limits: [-2, 2]}
  - {name: elbow, parent: shoulder, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-2, 2]}
effectors:
  - {name: tip, joint: elbow, point: [0.1, 0, 0]}
servos:
  # IDs as set with the Dynamixel Wizard
  base: {id: 1, model: XL330-M288}
  shoulder: {id: 2, model: XL330-M288, direction: -1}
  elbow: {id: 3, model: XL330-M288}
bus:
  port: /dev/ttyUSB0   # the U2D2
  baudrate: 1000000
  protocol: 2
poses:
  # where it parks
  home: {base: 0.0, shoulder: 0.5, elbow: 1.0}
  reach: {shoulder: -0.3, elbow: 0.2}
mirror: []
collision:
  radius: 0.015
  floor: 0.0            # the table top
"""


def test_the_reported_config_saves_as_written(tmp_path: Path) -> None:
    assert len(REPORTED.splitlines()) == 27
    path = tmp_path / "arm.yaml"
    path.write_text(REPORTED)
    arm = load_arm(path)
    assert arm.tree.joint("base").upper == pytest.approx(3.1400586728019073)  # in force
    save_arm(arm, path)  # Ctrl+S with no change
    assert path.read_text() == REPORTED
    home = dict(arm.poses)["home"].replace({"elbow": 1.25})
    save_arm(replace(arm, poses=(("home", home), *arm.poses[1:])), path)  # one pose edited
    after = path.read_text()
    assert after == REPORTED.replace("home: {base: 0.0, shoulder: 0.5, elbow: 1.0}",
                                     "home: {base: 0.0, shoulder: 0.5, elbow: 1.25}")
    assert "3.1400586728019073" not in after


def test_a_new_file_gets_the_limits_as_written_too(tmp_path: Path) -> None:
    path = tmp_path / "arm.yaml"
    path.write_text(REPORTED)
    copy = tmp_path / "copy.yaml"
    save_arm(load_arm(path), copy)  # save as
    text = copy.read_text()
    assert "limits: [-3.14159, 3.14159]" in text and "3.1400586728019073" not in text
    assert load_arm(copy).tree == load_arm(path).tree


def test_changed_limits_are_written_as_set(tmp_path: Path) -> None:
    path = tmp_path / "arm.yaml"
    path.write_text(REPORTED)
    arm = load_arm(path)
    save_arm(replace(arm, tree=arm.tree.replace_joint("base", lower=-1.5)), path)
    after = path.read_text()
    assert "limits: [-1.5, 3.14159]" in after  # the untouched upper limit stays the user's


NUMBERS = """\
version: 1
joints:
  - {name: a, axis: [0, 0, 1], xyz: [.5, -0.0, 1e-3], limits: [-1.5707963267948966, 3.14159]}
  - {name: b, parent: a, axis: [0, 1, 0], xyz: [0, 0, 0.30], limits: [-2, 2]}
servos:
  a: {id: 1, model: XL430-W250, offset: 1e-3}
poses:
  home: {a: .5, b: -0.0}
  up: {a: 1.5707963267948966, b: 1E-2}
"""


def test_untouched_numbers_keep_their_text_and_changed_ones_are_shortest(tmp_path: Path) -> None:
    path = tmp_path / "arm.yaml"
    path.write_text(NUMBERS)
    arm = load_arm(path)
    assert arm.servo("a").offset == 0.001 and dict(arm.poses)["up"]["b"] == 0.01
    save_arm(arm, path)
    assert path.read_text() == NUMBERS
    home = dict(arm.poses)["home"].replace({"b": 0.1 + 0.2, "a": 0.123456789})
    save_arm(replace(arm, poses=(("home", home), *arm.poses[1:])), path)
    assert path.read_text() == NUMBERS.replace("home: {a: .5, b: -0.0}",
                                               "home: {a: 0.123456789, b: 0.3}")
    animation = tmp_path / "dance.yaml"
    animation.write_text("version: 1\narm: arm.yaml\nkeyframes:\n  - {time: 0, pose: {a: .5}}\n"
                         "  - {time: 1e-1, pose: {a: 1.5707963267948966}}\n"
                         "  - {time: 2.50, pose: {b: -0.0}}\n")
    loaded = load_animation(animation)
    save_animation(loaded.with_timeline(loaded.timeline.move(2, 0.1 + 0.2)), animation)
    assert "{time: 0.30000000000000004, pose: {b: -0.0}}" in animation.read_text()
    assert "{time: 1e-1, pose: {a: 1.5707963267948966}}" in animation.read_text()


# -- animations, changed ------------------------------------------------------------------------


def _retimed_key(a: Animation) -> Animation:
    return a.with_timeline(a.timeline.move(len(a.timeline) - 1, a.timeline.keys[-1].time + 0.5))


def _renamed_pose(a: Animation) -> Animation:
    old = next(iter(a.library))
    keys = [replace(k, pose="renamed_pose") if k.pose == old else k for k in a.timeline.keys]
    return a.with_timeline(Timeline(a.tree, keys, a.library.renamed(old, "renamed_pose")))


ANIMATION_CHANGES: dict[str, Callable[[Animation], Animation]] = {
    "key time": _retimed_key,
    "all keys retimed": lambda a: a.with_timeline(a.timeline.scaled(1.5)),
    "renamed pose": _renamed_pose,
    "new pose": lambda a: a.with_timeline(a.timeline.with_library(
        a.library.with_pose("extra", {a.tree.names[0]: 0.1}))),
    "removed key": lambda a: a.with_timeline(a.timeline.delete(1)),
    "added key": lambda a: a.with_timeline(a.timeline.add_sampled(
        a.timeline.keys[1].departure + 0.05)),
    "loop": lambda a: a.with_loop(Loop(3)),
}


@pytest.mark.parametrize("change", list(ANIMATION_CHANGES))
@pytest.mark.parametrize("name", _ids(ANIMATIONS))
def test_a_changed_animation_keeps_comments_and_untouched_numbers(tree: Path, name: str,
                                                                  change: str) -> None:
    path = tree / "examples" / name
    before = path.read_text()
    animation = load_animation(path)
    changed = ANIMATION_CHANGES[change](animation)
    back = save_animation(changed, path)
    after = path.read_text()
    renames = {next(iter(animation.library)): "renamed_pose"} if change == "renamed pose" else {}
    if change not in ("removed key", "added key"):  # key indices shift: compared by value below
        assert_kept(before, after, renames)
    else:
        assert comment_lines(before) == comment_lines(after)
    check = Arm("check", changed.tree)
    wanted = parse_animation(Document(dump_animation(changed), str(path)), check)
    assert animation_to_data(parse_animation(Document(after, str(path)), check)) == \
        animation_to_data(wanted) == animation_to_data(back)
    assert not list(path.parent.glob("*.bak"))


def test_a_retimed_key_changes_its_time_alone(tree: Path) -> None:
    path = tree / "examples" / "omx_wave.yaml"
    before = path.read_text()
    save_animation(_retimed_key(load_animation(path)), path)
    assert path.read_text() == before.replace("- time: 10.0\n", "- time: 10.5\n")


# -- what is never lost -------------------------------------------------------------------------


def test_a_file_with_a_yaml_error_is_refused_at_its_line_and_kept(tmp_path: Path) -> None:
    path = tmp_path / "arm.yaml"
    path.write_text(REPORTED)
    arm = load_arm(path)
    broken = REPORTED.replace("  baudrate: 1000000\n", "  baudrate: [1000000\n")
    path.write_text(broken)  # edited in another program since the editor loaded it
    from robopose.errors import ConfigError

    with pytest.raises(ConfigError, match=r"arm.yaml:\d+: .*not saved"):
        save_arm(arm, path)
    assert path.read_text() == broken


def test_an_edit_through_an_alias_keeps_the_users_file_beside(tmp_path: Path) -> None:
    text = REPORTED.replace("limits: [-2, 2]}\n  - {name: elbow", "limits: &range [-2, 2]}\n"
                            "  - {name: elbow").replace("xyz: [0, 0, 0.1], limits: [-2, 2]",
                                                        "xyz: [0, 0, 0.1], limits: *range")
    path = tmp_path / "arm.yaml"
    path.write_text(text)
    arm = load_arm(path)
    save_arm(arm, path)
    assert path.read_text() == text  # unchanged: nothing to edit
    save_arm(replace(arm, tree=arm.tree.replace_joint("elbow", upper=1.0)), path)
    assert (tmp_path / "arm.yaml.bak").read_text() == text
    assert load_arm(path).tree.joint("elbow").upper == 1.0


def test_a_save_through_a_symbolic_link_edits_its_target(tmp_path: Path) -> None:
    target = tmp_path / "real.yaml"
    target.write_text(REPORTED)
    link = tmp_path / "arm.yaml"
    link.symlink_to(target)
    arm = load_arm(link)
    save_arm(_pose_added(arm), link)
    assert link.is_symlink()
    assert comment_lines(target.read_text()) == comment_lines(REPORTED)
    assert "wave" in dict(load_arm(link).poses)


def test_saving_over_a_hostile_file_is_refused_by_the_bounded_loader(tmp_path: Path) -> None:
    """The file a save merges into is read like every load: an alias bomb there is refused
    at its line before anything is built, and the file is left as it is."""
    from robopose.errors import ConfigError

    source = tmp_path / "arm.yaml"
    source.write_text(REPORTED)
    arm = load_arm(source)
    lines = ["a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"{chr(97 + i)}: &{chr(97 + i)} [{', '.join([f'*{chr(96 + i)}'] * 9)}]"
              for i in range(1, 10)]
    bomb = "\n".join(lines) + "\n"
    source.write_text(bomb)
    with pytest.raises(ConfigError, match=r"arm.yaml:\d+: YAML: more than 250,000 values.*not saved"):
        save_arm(arm, source)
    assert source.read_text() == bomb
