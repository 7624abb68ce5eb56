"""Animation file version 2: key tangents in files, version-1 files migrating, saves keeping both."""

from __future__ import annotations

import shutil
import textwrap
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robopose.config import load_arm
from robopose.config.animation_file import (
    dump_animation,
    load_animation,
    load_animation_and_arm,
    parse_animation,
)
from robopose.config.animation_save import save_animation
from robopose.config.source import Document
from robopose.errors import ConfigError
from robopose.model import Arm
from robopose.motion import Animation, Keyframe, Tangent, TangentMode, Timeline
from tests.helpers import CONFIGS, ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))
V1_EXAMPLES = [p for p in EXAMPLES if "\nversion: 1\n" in p.read_text()]
OMX = load_arm(CONFIGS / "openmanipulator_x.yaml")


def parse(text: str, arm: Arm = OMX, name: str = "anim.yaml") -> Animation:
    return parse_animation(Document(textwrap.dedent(text), name), arm)


def copy_example(tmp_path: Path, name: str) -> Path:
    """An example and the arm configs its ``arm:`` path names, copied into ``tmp_path``."""
    (tmp_path / "examples").mkdir(exist_ok=True)
    if not (tmp_path / "configs").exists():
        shutil.copytree(CONFIGS, tmp_path / "configs")
    return Path(shutil.copy(ROOT / "examples" / name, tmp_path / "examples" / name))


V2 = """\
    version: 2
    arm: ../configs/openmanipulator_x.yaml
    poses:
      up: {joint1: 0.0, joint2: -0.5}
    keyframes:
    - time: 0.0
      pose: up
    - time: 1.0
      pose: {joint1: 0.6, joint2: 0.1, gripper: 0.01}
      tangents:
        joint1: {mode: free, in: 0.2, out: -0.4}
        joint2: {mode: aligned, slope: 0.3}
        gripper: {mode: vector}
    - time: 2.0
      pose: up
      tangents:
        joint2: {mode: auto_clamped}   # the default, written out
    """


def test_a_version_2_file_loads_its_tangents():
    animation = parse(V2)
    timeline = animation.timeline
    assert dict(timeline[1].tangents) == {"joint1": Tangent.free(0.2, -0.4),
                                          "joint2": Tangent.aligned(0.3), "gripper": Tangent.vector()}
    assert not timeline[2].tangents  # auto-clamped is not stored
    assert timeline.tangents(1, "joint1") == (TangentMode.FREE, 0.2, -0.4)
    assert timeline.tangents(1, "joint2") == (TangentMode.ALIGNED, 0.3, 0.3)
    assert timeline.tangents(1, "gripper") == (TangentMode.VECTOR, 0.0, 0.0)  # keyed once: no segment


BAD = [
    ("      tangents: {knee: {mode: free, in: 0, out: 0}}\n", 9,
     "keyframes[1].tangents.knee: unknown joint 'knee'; the arm's joints: joint1"),
    ("      tangents: {joint3: {mode: vector}}\n", 9,
     "keyframes[1].tangents.joint3: joint 'joint3' has no key here to shape: the key's pose sets "
     "joint1, joint2"),
    ("      tangents: {joint1: {mode: bezier}}\n", 9,
     "keyframes[1].tangents.joint1.mode: expected one of auto_clamped, free, aligned, vector"),
    ("      tangents: {joint1: {mode: free, in: 0.5}}\n", 9,
     "keyframes[1].tangents.joint1: missing key 'out'"),
    ("      tangents: {joint1: {mode: vector, in: 0.5}}\n", 9,
     "keyframes[1].tangents.joint1.in: unknown key 'in'; allowed: mode"),
    ("      tangents: {joint1: {mode: aligned, in: 0.5, out: 0.5}}\n", 9,
     "keyframes[1].tangents.joint1.in: unknown key 'in'; allowed: mode, slope"),
    ("      tangents: {joint1: {mode: aligned, slope: fast}}\n", 9,
     "keyframes[1].tangents.joint1.slope: expected a number"),
    ("      tangents: {joint1: {mode: free, in: 1e300, out: 0}}\n", 9,
     "keyframes[1].tangents.joint1.in: 1e+300 is beyond any sane value"),
    ("      tangents: {joint1: {mode: free, in: .nan, out: 0}}\n", 9,
     "keyframes[1].tangents.joint1.in: expected a finite number"),
    ("      tangents: {joint1: free}\n", 9,
     "keyframes[1].tangents.joint1: expected a mapping such as {mode: free, in: 0.2, out: -0.4}"),
    ("      tangents: {joint1: {mode: vector}, joint1: {mode: free}}\n", 9, "duplicate key"),
    ("      tangents: [joint1]\n", 9, "keyframes[1].tangents: expected a mapping"),
    ("      tangents: {gripper_sub: {mode: vector}}\n", 9,
     "keyframes[1].tangents.gripper_sub: joint 'gripper_sub' has no key here to shape: it follows "
     "'gripper' (a mimic joint)"),
]


@pytest.mark.parametrize(("entry", "line", "message"), BAD, ids=[m.split(":")[0] + str(i)
                                                                  for i, (_, _, m) in enumerate(BAD)])
def test_bad_tangent_entries_give_located_errors(entry, line, message):
    text = ("version: 2\narm: x.yaml\nkeyframes:\n- time: 0\n  pose: {joint1: 0.0}\n"
            "- time: 1\n  pose: {joint1: 1.0, joint2: 0.5}\n  interpolation: smooth\n"
            + entry[4:] + "- time: 2\n  pose: {joint1: 0.0}\n")
    with pytest.raises(ConfigError) as info:
        parse_animation(Document(text, "bad.yaml"), OMX)
    assert info.value.file == "bad.yaml" and info.value.line == line, str(info.value)
    assert message in str(info.value), str(info.value)


def test_a_version_1_file_with_tangents_says_which_version_they_need():
    text = V2.replace("version: 2", "version: 1")
    with pytest.raises(ConfigError, match=r"anim.yaml:10: keyframes\[1\].tangents: key tangents need "
                                          r"version 2; this file says version 1 \(write version: 2\)"):
        parse(text)


@pytest.mark.parametrize("version", [3, 17])
def test_a_newer_version_is_refused_saying_which_robopose_reads_what(version):
    with pytest.raises(ConfigError) as info:
        parse(f"version: {version}\narm: x.yaml\n")
    message = str(info.value)
    assert message.startswith(f"anim.yaml:1: version: version {version} is newer than this robopose reads")
    assert "reads animation versions 1 to 2" in message and "robopose 0." in message
    assert "open it with the robopose that wrote it" in message


def test_version_0_is_refused():
    with pytest.raises(ConfigError, match=r"anim.yaml:1: version: unsupported version 0; robopose .* reads "
                                          r"animation versions 1 to 2"):
        parse("version: 0\narm: x.yaml\n")


# -- migration of version-1 files ------------------------------------------------------------------


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_bundled_example_loads_and_saves_back_as_it_is(path, tmp_path):
    animation = load_animation(path)
    copy = copy_example(tmp_path, path.name)
    save_animation(animation, copy)  # nothing changed: the file stays as it is, its version too
    assert copy.read_text() == path.read_text()


def test_the_version_1_examples_are_there():
    assert {p.name for p in V1_EXAMPLES} >= {"omx_wave.yaml", "omx_pick_place.yaml",
                                              "branching_dance.yaml"}


@pytest.mark.parametrize("path", V1_EXAMPLES, ids=lambda p: p.name)
def test_a_version_1_example_loads_with_every_tangent_auto_clamped(path):
    timeline = load_animation(path).timeline
    assert all(not key.tangents for key in timeline.keys)
    for i in range(len(timeline)):
        for joint in timeline.resolved(i):
            assert timeline.tangents(i, joint).mode is TangentMode.AUTO_CLAMPED


@pytest.mark.parametrize("path", V1_EXAMPLES, ids=lambda p: p.name)
def test_a_version_1_file_becomes_version_2_when_a_tangent_is_saved_into_it(path, tmp_path):
    copy = copy_example(tmp_path, path.name)
    animation, arm = load_animation_and_arm(copy)
    timeline = animation.timeline
    joint = next(iter(timeline.resolved(1)))
    edited = animation.with_timeline(timeline.with_tangent(1, joint, "aligned", 0.125))
    save_animation(edited, copy)
    before, after = path.read_text(), copy.read_text()
    assert after.count("version: 2") == 1 and "version: 1" not in after
    assert f"tangents: {{{joint}: {{mode: aligned, slope: 0.125}}}}" in after
    comments = [line for line in before.splitlines() if line.lstrip().startswith("#")]
    assert comments and all(line in after.splitlines() for line in comments)  # the user's words stay
    assert len(after.splitlines()) == len(before.splitlines()) + 1  # one line more, nothing else moved
    assert load_animation(copy, arm) == edited
    assert [p.name for p in copy.parent.iterdir()] == [path.name]  # merged in place, no .bak


def test_removing_the_last_tangent_keeps_version_2(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text(textwrap.dedent(V2))
    animation = load_animation(path, OMX)
    timeline = animation.timeline
    for joint in list(timeline[1].tangents):
        timeline = timeline.with_tangent(1, joint, "auto_clamped")
    save_animation(animation.with_timeline(timeline), path)
    text = path.read_text()
    assert text.startswith("version: 2\n") and "tangents:\n        joint1" not in text
    assert "joint2: {mode: auto_clamped}   # the default, written out" in text  # kept as written
    assert load_animation(path, OMX) == animation.with_timeline(timeline)


def test_a_new_file_is_written_with_the_lowest_version_that_holds_it(tmp_path):
    animation = parse(V2)
    keys = [Keyframe(k.time, k.pose, k.interpolation, k.hold) for k in animation.timeline.keys]
    plain = animation.with_timeline(Timeline(animation.tree, keys, animation.library))
    save_animation(plain, tmp_path / "plain.yaml")
    save_animation(animation, tmp_path / "curves.yaml")
    assert (tmp_path / "plain.yaml").read_text().startswith("version: 1\n")
    text = (tmp_path / "curves.yaml").read_text()
    assert text.startswith("version: 2\n")
    assert ("  tangents:\n"
            "    joint1: {mode: free, in: 0.2, out: -0.4}\n"
            "    joint2: {mode: aligned, slope: 0.3}\n"
            "    gripper: {mode: vector}\n") in text
    assert load_animation(tmp_path / "curves.yaml", OMX) == animation


# -- load → edit → save → load ---------------------------------------------------------------------

_SLOPES = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False)


@st.composite
def tangent_edits(draw, timeline: Timeline) -> Timeline:
    for _ in range(draw(st.integers(1, 6))):
        index = draw(st.integers(0, len(timeline) - 1))
        joint = draw(st.sampled_from(sorted(timeline.resolved(index))))
        mode = draw(st.sampled_from(list(TangentMode)))
        if mode is TangentMode.FREE:
            timeline = timeline.with_tangent(index, joint, mode, draw(_SLOPES), draw(_SLOPES))
        elif mode is TangentMode.ALIGNED:
            timeline = timeline.with_tangent(index, joint, mode, out_slope=draw(_SLOPES))
        else:
            timeline = timeline.with_tangent(index, joint, mode)
    if draw(st.booleans()):
        timeline = timeline.move(len(timeline) - 1, timeline[-1].time + draw(st.floats(0.0, 2.0)))
    return timeline


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(V1_EXAMPLES), st.data())
def test_load_edit_save_load_keeps_every_key_and_tangent(tmp_path, example, data):
    copy = copy_example(tmp_path, example.name)
    animation, arm = load_animation_and_arm(copy)
    first = animation.with_timeline(data.draw(tangent_edits(animation.timeline)))
    save_animation(first, copy)
    back = load_animation(copy, arm)
    assert back == first
    for i, key in enumerate(back.timeline.keys):
        assert key.tangents == first.timeline[i].tangents
        for joint in back.timeline.resolved(i):
            assert back.timeline.tangents(i, joint) == first.timeline.tangents(i, joint)
    second = back.with_timeline(data.draw(tangent_edits(back.timeline)))  # and once more over v2
    save_animation(second, copy)
    assert load_animation(copy, arm) == second
    assert parse_animation(Document(dump_animation(second), "fresh.yaml"), arm) == second
