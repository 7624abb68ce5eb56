"""robopose capture: teach mode on the simulated bus, saving into poses and animation files."""

import shutil
from pathlib import Path

import yaml

from robopose.cli.main import main
from robopose.config import load_arm
from robopose.config.animation_file import load_animation

ROOT = Path(__file__).resolve().parents[2]
OMX = str(ROOT / "configs" / "openmanipulator_x.yaml")


def test_capture_once_saves_the_measured_pose(tmp_path, capsys):
    poses = tmp_path / "poses.yaml"
    args = ["capture", OMX, "--virtual", "--once", "--save", str(poses), "--name", "here"]
    assert main(args) == 0
    assert main(args) == 0  # a second capture gets a fresh name
    out = capsys.readouterr().out
    assert "released joint1, joint2, joint3, joint4, gripper" in out
    data = yaml.safe_load(poses.read_text())
    assert set(data["poses"]) == {"here", "here_2"}
    rest = load_arm(OMX).named_pose("rest")
    for name, value in data["poses"]["here"].items():
        assert abs(value - rest[name]) < 0.002


def test_capture_into_an_animation_files_pose_library(tmp_path):
    examples = tmp_path / "examples"
    examples.mkdir()
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    target = examples / "omx_wave.yaml"
    shutil.copy(ROOT / "examples" / "omx_wave.yaml", target)
    assert main(["capture", OMX, "--virtual", "--once", "--joints", "joint1,joint4",
                 "--save", str(target), "--name", "taught"]) == 0
    animation = load_animation(target, load_arm(OMX))
    assert "taught" in animation.library and "raised" in animation.library


def test_capture_of_an_unknown_joint_exits_2(capsys):
    assert main(["capture", OMX, "--virtual", "--once", "--joints", "elbow"]) == 2
    assert "unknown joint with a servo 'elbow'" in capsys.readouterr().err
