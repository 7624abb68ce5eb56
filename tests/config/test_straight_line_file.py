"""A key frame's ``path: {line: EFFECTOR}`` in animation files: load, save in place, check."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from robopose.cli.main import main
from robopose.config import load_arm
from robopose.config.animation_file import load_animation
from robopose.config.animation_save import save_animation
from robopose.config.export import read_csv
from robopose.errors import ConfigError
from robopose.motion.cartesian import LinePath, StraightPaths
from robopose.motion.turns import Turn
from tests.helpers import CONFIGS, ROOT

OMX = load_arm(CONFIGS / "openmanipulator_x.yaml")
EXAMPLE = ROOT / "examples" / "omx_line.yaml"

FILE = """\
# a straight move down, as written by hand
version: 2
arm: {arm}
poses:
  above: {{joint1: 0.6, joint2: -0.2, joint3: 0.1, joint4: 1.0}}
  down: {{joint1: 0.6, joint2: 0.2, joint3: 0.2, joint4: 0.95}}
keyframes:
- time: 0.0
  pose: above
- time: 1.0
  pose: above
  interpolation: ease
  path: {{line: end_effector}}   # straight down
- time: 2.50
  pose: down
"""


def out_of_reach(text: str = FILE) -> str:
    """``text`` with two poses whose straight line between the gripper's points passes out of
    the arm's reach."""
    text = text.replace("down: {{joint1: 0.6, joint2: 0.2, joint3: 0.2, joint4: 0.95}}",
                        "down: {{joint1: 0.649, joint2: -1.421, joint3: -0.204, joint4: -0.335}}")
    return text.replace("above: {{joint1: 0.6, joint2: -0.2, joint3: 0.1, joint4: 1.0}}",
                        "above: {{joint1: 0.663, joint2: 0.918, joint3: 0.328, joint4: -0.369}}")


def write(tmp_path, text: str = FILE, **fields):
    path = tmp_path / "line.yaml"
    path.write_text(text.format(arm=CONFIGS / "openmanipulator_x.yaml", **fields))
    return path


def test_a_path_loads_onto_the_segment_its_key_starts(tmp_path):
    anim = load_animation(write(tmp_path), OMX)
    assert anim.paths == StraightPaths.of({1: LinePath("end_effector")})
    assert dict(anim.paths) == {1: LinePath("end_effector")}
    anim.sample_uniform(100.0)  # the line is followed: no error


def test_a_save_keeps_what_the_user_wrote_and_loads_again(tmp_path):
    path = write(tmp_path)
    anim = load_animation(path, OMX)
    moved = anim.with_timeline(anim.timeline.move(2, 3.0))
    back = save_animation(moved, path)
    text = path.read_text()
    assert "# a straight move down, as written by hand" in text
    assert "  path: {line: end_effector}   # straight down\n" in text
    assert "- time: 3.0\n" in text and "version: 2\n" in text
    assert back == moved and load_animation(path, OMX) == moved


def test_a_path_added_or_removed_is_saved_in_place(tmp_path):
    path = write(tmp_path)
    anim = load_animation(path, OMX)
    plain = save_animation(replace(anim, paths=StraightPaths()), path)
    assert not plain.paths and "path:" not in path.read_text()
    assert "# a straight move down" in path.read_text()
    again = save_animation(replace(plain, paths=StraightPaths.of({0: LinePath("end_effector")})), path)
    assert again.paths == StraightPaths.of({0: LinePath("end_effector")})
    assert load_animation(path, OMX) == again


def test_a_new_file_with_paths_is_version_2_and_reads_back(tmp_path):
    anim = load_animation(EXAMPLE, OMX)
    out = tmp_path / "copy.yaml"
    back = save_animation(anim, out)
    assert out.read_text().startswith("version: 2\n")
    assert back == anim and len(back.paths) == 5


@pytest.mark.parametrize(("change", "line", "message"), [
    ("  path: {line: end_effector}   # straight down", 13,
     "keyframes[1].path: key paths need version 2; this file says version 1"),
    ("  path: {line: hand}", 13,
     "keyframes[1].path.line: unknown effector 'hand'; the arm's effectors: end_effector, gripper"),
    ("  path: end_effector", 13, "keyframes[1].path: expected a mapping such as {line: end_effector}"),
    ("  path: {arc: end_effector}", 13, "keyframes[1].path"),
])
def test_a_bad_path_is_refused_at_its_line(tmp_path, change, line, message):
    text = FILE.replace("  path: {{line: end_effector}}   # straight down",
                        change.replace("{", "{{").replace("}", "}}"))
    if "version 1" in message:
        text = text.replace("version: 2", "version: 1")
    with pytest.raises(ConfigError) as caught:
        load_animation(write(tmp_path, text), OMX)
    assert f"line.yaml:{line}: {message}" in str(caught.value)


def test_the_last_key_and_a_step_key_cannot_start_a_line(tmp_path):
    last = FILE + "  path: {{line: end_effector}}\n"
    with pytest.raises(ConfigError, match=r"line.yaml:16: keyframes\[2\].path: the last key frame has"):
        load_animation(write(tmp_path, last), OMX)
    step = FILE.replace("interpolation: ease", "interpolation: step")
    with pytest.raises(ConfigError, match="a straight line cannot follow a step key frame"):
        load_animation(write(tmp_path, step), OMX)


def test_version_1_files_without_paths_load_as_before(tmp_path):
    text = FILE.replace("version: 2", "version: 1")
    text = text.replace("  path: {{line: end_effector}}   # straight down\n", "")
    anim = load_animation(write(tmp_path, text), OMX)
    assert not anim.paths


def test_robopose_check_runs_the_pre_flight_on_straight_segments(tmp_path, capsys):
    assert main(["check", str(CONFIGS / "openmanipulator_x.yaml"), str(EXAMPLE)]) == 0
    out = capsys.readouterr().out
    assert "ok: every joint stays within its limits and caps" in out
    assert "collisions: 12.400 s at 100 Hz" in out and "ok: no contact" in out


def test_robopose_check_reports_a_line_out_of_reach_with_time_and_distance(tmp_path, capsys):
    text = out_of_reach()
    text = text.replace("path: {{line: end_effector}}", "path: {{line: end_effector, turn: free}}")
    path = write(tmp_path, text)
    assert main(["check", str(CONFIGS / "openmanipulator_x.yaml"), str(path)]) == 1
    out = capsys.readouterr().out
    assert ("pre-flight: segment 1 (key frames 1→2), straight line of end_effector: leaves the "
            "reachable space") in out
    assert " s, " in out and " m along the " in out


def test_robopose_play_refuses_a_line_out_of_reach_before_it_moves(tmp_path, capsys):
    text = out_of_reach()
    path = write(tmp_path, text)
    assert main(["play", str(CONFIGS / "openmanipulator_x.yaml"), str(path), "--virtual"]) == 1
    captured = capsys.readouterr()
    assert "leaves the reachable space" in captured.err and "playing" not in captured.out


def test_the_example_loads_with_the_arm_it_names():
    anim = load_animation(EXAMPLE)
    assert sorted(anim.paths) == [1, 4, 5, 6, 9]


def test_a_path_stays_on_its_key_when_a_key_before_it_is_deleted(tmp_path):
    path = tmp_path / "omx_line.yaml"
    path.write_text(EXAMPLE.read_text().replace("../configs/", f"{CONFIGS}/"))
    anim = load_animation(path)
    edited = anim.with_timeline(anim.timeline.delete(2))  # at_pick, the end of the first line
    assert sorted(edited.paths) == [1, 3, 4, 5, 8]  # the first line now runs to the grip key
    assert sorted(anim.with_timeline(anim.timeline.delete(1)).paths) == [3, 4, 5, 8]
    back = save_animation(edited, path)
    assert back == edited and load_animation(path) == edited
    assert "path: {line: end_effector}    # straight up with it" in path.read_text()


def test_a_turn_is_read_saved_and_refused_by_name(tmp_path):
    path = write(tmp_path, FILE.replace("path: {{line: end_effector}}",
                                        "path: {{line: end_effector, turn: free}}"))
    anim = load_animation(path, OMX)
    assert anim.paths[1] == LinePath("end_effector", Turn.FREE)
    framed = replace(anim, paths=StraightPaths.of({1: LinePath("end_effector", Turn.DIRECTION)}))
    save_animation(framed, path)
    assert "  path: {line: end_effector, turn: direction}   # straight down\n" in path.read_text()
    assert load_animation(path, OMX) == framed
    path.write_text(path.read_text().replace("turn: direction", "turn: pitch"))
    assert load_animation(path, OMX).paths[1] == LinePath("end_effector", Turn.PITCH)
    path.write_text(path.read_text().replace("turn: pitch", "turn: sideways"))
    with pytest.raises(ConfigError, match=r"line.yaml:13: keyframes\[1\].path.turn: .*'sideways'"):
        load_animation(path, OMX)


def test_robopose_export_writes_the_straight_samples(tmp_path):
    out = tmp_path / "line.csv"
    assert main(["export", str(CONFIGS / "openmanipulator_x.yaml"), str(EXAMPLE), "--out", str(out)]) == 0
    written = read_csv(out)
    anim = load_animation(EXAMPLE, OMX)
    np.testing.assert_array_equal(written.q, anim.sample_many(written.times))
    assert not np.allclose(written.q, anim.timeline.sample_many(written.times))


def test_robopose_check_reports_a_flip_by_the_continuity_rule(tmp_path, capsys):
    text = FILE.replace("above: {{joint1: 0.6, joint2: -0.2, joint3: 0.1, joint4: 1.0}}",
                        "above: {{joint1: 0.02, joint2: -1.2, joint3: 0.3, joint4: 0.0}}")
    text = text.replace("down: {{joint1: 0.6, joint2: 0.2, joint3: 0.2, joint4: 0.95}}",
                        "down: {{joint1: 3.0, joint2: -1.2, joint3: 0.3, joint4: 0.0}}")
    text = text.replace("path: {{line: end_effector}}", "path: {{line: end_effector, turn: free}}")
    assert main(["check", str(CONFIGS / "openmanipulator_x.yaml"), str(write(tmp_path, text))]) == 1
    out = capsys.readouterr().out
    assert "straight line of end_effector: joint1 would flip, a step of " in out
    assert "(at most 0.15 in 10 ms) at " in out and " m along the " in out


def test_a_turn_the_arm_cannot_hold_names_the_turn_it_can(tmp_path):
    """The example's line across with the gripper's direction slerped: four joints cannot, and
    the finding says turn: pitch can; where pitch cannot either, that the point alone can."""
    from robopose.motion import PathError

    text = EXAMPLE.read_text().replace("path: {line: end_effector, turn: pitch}",
                                       "path: {line: end_effector}")
    path = tmp_path / "across.yaml"
    path.write_text(text.replace("arm: ../configs/", f"arm: {CONFIGS}/"))
    with pytest.raises(PathError) as info:
        load_animation(path, OMX).sample_uniform(100.0)
    assert info.value.segment == 5 and "(turning its direction)" in str(info.value)
    assert "turn: pitch can follow it, holding the effector's angle to the arm's plane" in str(info.value)
    assert "turn: free" not in str(info.value)


def test_a_line_out_of_reach_for_its_point_gives_no_such_hint(tmp_path, capsys):
    text = out_of_reach()
    assert main(["check", str(CONFIGS / "openmanipulator_x.yaml"), str(write(tmp_path, text))]) == 1
    out = capsys.readouterr().out
    assert "(turning its direction): leaves the reachable space" in out and "alone" not in out


SLIDING_BASE = """\
version: 1
name: lift first
joints:
  - {name: lift, type: prismatic, axis: [0, 0, 1], xyz: [0, 0, 0], limits: [0.0, 0.2]}
  - {name: yaw, parent: lift, type: revolute, axis: [0, 0, 1], xyz: [0, 0, 0.1], limits: [-2.0, 2.0]}
  - {name: arm, parent: yaw, type: revolute, axis: [0, 1, 0], xyz: [0.2, 0, 0], limits: [-2.0, 2.0]}
effectors:
  - {name: tip, joint: arm, point: [0.1, 0, 0], axis: [1, 0, 0]}
"""


def test_a_pitch_on_an_arm_whose_base_slides_is_refused_at_its_line(tmp_path):
    arm = tmp_path / "lift.yaml"
    arm.write_text(SLIDING_BASE)
    path = tmp_path / "line.yaml"
    path.write_text("version: 2\narm: lift.yaml\nkeyframes:\n- time: 0.0\n  pose: {yaw: 0.1}\n"
                    "  path: {line: tip, turn: pitch}\n- time: 1.0\n  pose: {yaw: 0.6}\n")
    with pytest.raises(ConfigError, match=r"line.yaml:6: keyframes\[0\].path.turn: turn: pitch needs tip's "
                                          r"chain to start with a joint that turns; its first moving joint, "
                                          r"'lift', slides"):
        load_animation(path)
