import textwrap
from pathlib import Path

import pytest
from hypothesis import given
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
from robopose.motion import Animation, Interpolation, Keyframe, Loop, PoseLibrary, Timeline, check
from tests.helpers import CONFIGS, ROOT
from tests.motion.support import TREE, partial_poses, timelines

EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))
OMX = load_arm(CONFIGS / "openmanipulator_x.yaml")


def parse(text: str, arm: Arm = OMX, name: str = "anim.yaml") -> Animation:
    return parse_animation(Document(textwrap.dedent(text), name), arm)


def test_the_three_examples_exist():
    assert {p.name for p in EXAMPLES} >= {"omx_wave.yaml", "omx_pick_place.yaml", "branching_dance.yaml"}


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples_load_pass_the_preflight_and_round_trip(path, tmp_path):
    animation, arm = load_animation_and_arm(path)
    assert animation.arm_path.as_posix().startswith("../configs/")
    assert animation.resolved_arm_path.resolve() == arm.source.resolve()
    report = check(arm, animation)
    assert report.ok, report.format()
    assert not report.warnings, report.warnings
    (tmp_path / "examples").mkdir()
    copy = tmp_path / "examples" / path.name
    save_animation(animation, copy)
    assert load_animation(copy, arm) == animation
    assert load_animation(path) == animation  # arm loaded from the file's arm: path


@st.composite
def animations(draw):
    library = PoseLibrary(TREE, {f"p{i}": draw(partial_poses()) for i in range(draw(st.integers(0, 3)))})
    tl = draw(timelines())
    keys = list(tl.keys)
    if library:
        for i in draw(st.sets(st.integers(0, len(keys) - 1))):
            keys[i] = Keyframe(keys[i].time, draw(st.sampled_from(list(library))), keys[i].interpolation,
                               keys[i].hold)
    loop = draw(st.sampled_from([Loop(), Loop(3), Loop.infinite()]))
    return Animation("../arms/scara.yaml", Timeline(TREE, keys, library), loop)


@given(animations())
def test_load_of_save_is_the_same_animation(animation):
    text = dump_animation(animation)
    back = parse_animation(Document(text, "a.yaml"), Arm("scara", TREE))
    assert back == animation
    assert dump_animation(back) == text  # stable: saving again changes nothing


def test_saved_text_is_in_a_fixed_order_with_one_pose_per_line(tmp_path):
    animation = parse("""\
        version: 1
        arm: ../configs/openmanipulator_x.yaml
        keyframes:
          - {pose: {joint2: 0.5, joint1: 0.25}, time: 0}
          - {time: 2, pose: {gripper: 0.01}, hold: 0.5, interpolation: ease}
        """)
    path = tmp_path / "a.yaml"
    save_animation(animation, path)
    assert path.read_text() == textwrap.dedent("""\
        version: 1
        arm: ../configs/openmanipulator_x.yaml
        loop: 1
        poses: {}
        keyframes:
        - time: 0.0
          pose: {joint1: 0.25, joint2: 0.5}
          interpolation: smooth
        - time: 2.0
          pose: {gripper: 0.01}
          interpolation: ease
          hold: 0.5
        """)
    assert [p.name for p in tmp_path.iterdir()] == ["a.yaml"]  # no temporary file left


def test_a_failed_save_leaves_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "a.yaml"
    path.write_text("old\n")
    animation = Animation("arm.yaml", Timeline(TREE, [Keyframe(0.0, "p")], {"p": {"elbow": 1.0}}))

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr("os.replace", boom)
    with pytest.raises(OSError, match="disk full"):
        save_animation(animation, path)
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["a.yaml"]


BAD = [
    ("version: 1\narm: x.yaml\nspeed: 2\n", 3,
     "speed: unknown key 'speed'; allowed: version, arm, loop, markers, poses, keyframes"),
    ("version: 3\narm: x.yaml\n", 1, "version: version 3 is newer than this robopose reads"),
    ("version: 1\n", 1, "missing key 'arm'"),
    ("version: 1\narm: x.yaml\nposes:\n  up: {knee: 1.0}\n", 4,
     "poses.up.knee: unknown joint 'knee'; the arm's joints: joint1, joint2, joint3, joint4, gripper"),
    ("version: 1\narm: x.yaml\nposes:\n  up: {}\n", 4, "poses.up: a pose sets at least one joint"),
    ("version: 1\narm: x.yaml\nposes:\n  up: {joint1: high}\n", 4, "poses.up.joint1: expected a number"),
    ("version: 1\narm: x.yaml\nposes:\n  up: {joint1: 0.1}\nkeyframes:\n  - {time: 0, pose: down}\n", 6,
     "keyframes[0].pose: unknown pose 'down'; poses: up"),
    ("version: 1\narm: x.yaml\nkeyframes:\n  - {time: 0, pose: {joint1: 0}, interpolation: cubic}\n", 4,
     "keyframes[0].interpolation: expected one of step, linear, smooth, ease, got 'cubic'"),
    ("version: 1\narm: x.yaml\nkeyframes:\n  - {time: 1, pose: {joint1: 0}, hold: 0.5}\n"
     "  - {time: 1.2, pose: {joint1: 1}}\n", 5,
     "keyframes[1].time: 1.2 s must come after the previous key frame's time 1 s + hold 0.5 s"),
    ("version: 1\narm: x.yaml\nkeyframes:\n  - {time: -1, pose: {joint1: 0}}\n", 4,
     "keyframes[0].time: expected a number ≥ 0"),
    ("version: 1\narm: x.yaml\nkeyframes:\n  - {time: 0, pose: {joint1: 0}, ease: true}\n", 4,
     "keyframes[0].ease: unknown key 'ease'; allowed: time, pose, interpolation, hold"),
    ("version: 1\narm: x.yaml\nloop: sometimes\n", 3, "loop: expected a play count ≥ 1 or 'forever'"),
    ("version: 1\narm: x.yaml\nloop: 0\n", 3, "loop: expected an integer"),
    ("version: 1\narm: x.yaml\nkeyframes: [\n", 4, "YAML syntax"),
]


@pytest.mark.parametrize(("text", "line", "message"), BAD, ids=[m.split(":")[0] for _, _, m in BAD])
def test_bad_files_give_located_errors(text, line, message):
    with pytest.raises(ConfigError) as info:
        parse_animation(Document(text, "bad.yaml"), OMX)
    assert info.value.file == "bad.yaml" and info.value.line == line, str(info.value)
    assert message in str(info.value)


def test_a_missing_arm_config_is_reported_at_the_arm_key(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("version: 1\narm: ../nowhere.yaml\nkeyframes: []\n")
    with pytest.raises(ConfigError, match=r"a.yaml:2: arm: arm config not found: .*nowhere.yaml"):
        load_animation(path)
    with pytest.raises(ConfigError, match="cannot read"):
        load_animation(tmp_path / "missing.yaml")


def test_masked_keys_and_holds_survive_the_file(tmp_path):
    text = (Path(ROOT) / "examples" / "omx_pick_place.yaml").read_text()
    animation = parse_animation(Document(text, "p.yaml"), OMX)
    grip = [k for k in animation.timeline.keys if k.pose == "grip"]
    assert grip and grip[0].hold == 0.3 and grip[0].interpolation is Interpolation.EASE
    assert animation.library["grip"].names == ("gripper",)


def test_an_arm_config_given_as_the_animation_says_so():
    arm = load_arm(CONFIGS / "planar_3link.yaml")
    with pytest.raises(ConfigError, match="this is an arm config, not an animation"):
        load_animation(CONFIGS / "planar_3link.yaml", arm)
