import re
import textwrap

import numpy as np

from robopose.cli.main import main
from robopose.collision import CollisionChecker
from robopose.config import load_arm
from robopose.config.animation_file import load_animation
from tests.helpers import CONFIGS

OMX = CONFIGS / "openmanipulator_x.yaml"

# From home, down through the table in 3 s (within the velocity and acceleration caps).
DIVE = """\
    version: 1
    arm: ARM
    keyframes:
      - {time: 0.0, pose: {joint1: 0.0, joint2: -1.05, joint3: 0.35, joint4: 0.7}, interpolation: ease}
      - {time: 3.0, pose: {joint2: 1.5, joint3: 0.0, joint4: 0.0}}
    """


def test_an_animation_through_the_table_exits_1_naming_time_and_pair(tmp_path, capsys):
    path = tmp_path / "dive.yaml"
    path.write_text(textwrap.dedent(DIVE).replace("ARM", str(OMX)))
    assert main(["check", str(OMX), str(path)]) == 1
    out = capsys.readouterr().out
    assert "ok: every joint stays within its limits and caps" in out  # only the collision fails
    assert "1 contact(s):" in out and "overlap by" in out
    found = re.search(r"gripper hits floor at ([0-9.]+) s", out)
    assert found is not None
    printed = float(found.group(1))
    arm = load_arm(OMX)
    assert arm.collision is not None
    timeline = load_animation(path, arm).timeline
    t = np.arange(0.0, timeline.duration, 1e-4)
    clear = CollisionChecker(arm.tree, arm.collision).clearance(timeline.sample_many(t))
    assert abs(printed - t[np.argmax(clear <= 0)]) <= 1.5e-3


def test_a_named_pose_in_collision_exits_1(tmp_path, capsys):
    text = OMX.read_text().replace(
        "rest: {joint1: 0.0, joint2: -1.2, joint3: 1.3, joint4: 0.0, gripper: 0.0}",
        "rest: {joint1: 0.0, joint2: 1.5, joint3: 0.0, joint4: 0.0, gripper: 0.0}")
    config = tmp_path / "arm.yaml"
    config.write_text(text)
    assert main(["check", str(config)]) == 1
    out = capsys.readouterr().out
    assert "collision in pose 'rest': gripper hits floor" in out and "\nok\n" not in out


def test_a_clear_config_says_what_was_checked(capsys):
    assert main(["check", str(OMX)]) == 0
    out = capsys.readouterr().out
    assert "collisions: 16 pairs checked; the named poses (home, rest) are clear" in out


def test_play_refuses_an_animation_through_the_table_before_opening_the_bus(tmp_path, capsys,
                                                                            monkeypatch):
    import robopose.cli.play as play

    path = tmp_path / "dive.yaml"
    path.write_text(textwrap.dedent(DIVE).replace("ARM", str(OMX)))

    def no_bus(*args, **kwargs):
        raise AssertionError("the bus was opened for a colliding motion")

    monkeypatch.setattr(play, "open_session", no_bus)
    assert main(["play", str(OMX), str(path), "--virtual", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "gripper hits floor at" in err and "refusing to play a motion that collides" in err
