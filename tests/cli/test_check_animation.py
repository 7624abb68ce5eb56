import textwrap

import pytest

from robopose.cli.main import main
from robopose.config import load_arm
from robopose.config.animation_file import load_animation
from robopose.motion import check
from tests.helpers import CONFIGS, ROOT

EXAMPLES = ROOT / "examples"
OMX = CONFIGS / "openmanipulator_x.yaml"


def write(tmp_path, text: str, name: str = "anim.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).replace("ARM", str(OMX)))
    return path


FAST = """\
    version: 1
    arm: ARM
    keyframes:
      - {time: 0.0, pose: {joint1: 0.0, joint2: 0.0}, interpolation: ease}
      - {time: 0.5, pose: {joint1: 1.5}, interpolation: ease}
      - {time: 2.5, pose: {joint1: 1.6}}
    """


@pytest.mark.parametrize(("config", "animation"), [
    ("openmanipulator_x.yaml", "omx_wave.yaml"),
    ("openmanipulator_x.yaml", "omx_pick_place.yaml"),
    ("planar_branching.yaml", "branching_dance.yaml"),
])
def test_bundled_examples_fit_and_exit_0(config, animation, capsys):
    assert main(["check", str(CONFIGS / config), str(EXAMPLES / animation)]) == 0
    out = capsys.readouterr().out
    assert "pre-flight:" in out and "ok: every joint stays within its limits and caps" in out


def test_an_excess_prints_the_report_and_exits_1(tmp_path, capsys):
    path = write(tmp_path, FAST)
    assert main(["check", str(OMX), str(path)]) == 1
    out = capsys.readouterr().out
    assert "joint1: velocity" in out and "exceeds the cap 2 rad/s" in out
    assert "joint1: acceleration" in out


def test_retime_writes_a_copy_that_fits(tmp_path, capsys):
    path = write(tmp_path, FAST)
    (tmp_path / "out").mkdir()
    out_path = tmp_path / "out" / "fixed.yaml"
    assert main(["check", str(OMX), str(path), "--retime", str(out_path)]) == 1
    out = capsys.readouterr().out
    assert "retime: segment 0 (key frames 0→1) 0.500 s →" in out and "segment 1" not in out
    fixed = load_animation(out_path)  # its arm: path still resolves
    assert check(load_arm(OMX), fixed).ok
    assert fixed.timeline.segment_durations[1] == pytest.approx(2.0)
    assert main(["check", str(OMX), str(out_path)]) == 0


def test_retime_moves_the_markers_with_the_stretched_motion(tmp_path, capsys):
    text = FAST.replace("    keyframes:", "    markers: {up: 0.5, halfway: 1.5, end: 2.5}\n    keyframes:")
    path = write(tmp_path, text.replace("version: 1", "version: 2"))
    out_path = tmp_path / "fixed.yaml"
    assert main(["check", str(OMX), str(path), "--retime", str(out_path)]) == 1
    fixed = load_animation(out_path)
    keys = [k.time for k in fixed.timeline.keys]
    marks = {m.name: m.time for m in fixed.markers}
    assert keys[1] > 0.5  # the first segment was stretched
    assert marks["up"] == pytest.approx(keys[1]) and marks["end"] == pytest.approx(keys[2])
    assert marks["halfway"] == pytest.approx(keys[1] + 0.5 * (keys[2] - keys[1]))


def test_a_bad_animation_exits_2_with_the_located_error(tmp_path, capsys):
    path = write(tmp_path, """\
        version: 1
        arm: ARM
        keyframes:
          - {time: 0.0, pose: {elbow: 0.0}}
        """)
    assert main(["check", str(OMX), str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:4: keyframes[0].pose.elbow: unknown joint 'elbow'; the arm's joints: joint1" in err


def test_the_config_given_wins_over_the_animations_arm(tmp_path, capsys):
    path = write(tmp_path, FAST.replace("pose: {joint1: 0.0, joint2: 0.0}", "pose: {j1: 0.0}")
                 .replace("joint1", "j1"))
    planar = CONFIGS / "planar_3link.yaml"
    code = main(["check", str(planar), str(path), "--rate", "50"])
    out = capsys.readouterr().out
    assert code == 1 and "note: the animation names the arm" in out and "50 Hz" in out


def test_retime_into_a_missing_directory_names_it(tmp_path, capsys):
    out = tmp_path / "missing" / "fixed.yaml"
    code = main(["check", str(CONFIGS / "openmanipulator_x.yaml"),
                 str(CONFIGS.parent / "examples" / "omx_wave.yaml"), "--retime", str(out)])
    assert code == 2
    assert f"--retime '{out}': no such directory '{out.parent}'" in capsys.readouterr().err


def test_a_motion_that_is_not_finite_fails_the_check_with_exit_1(monkeypatch, capsys):
    # The loaders refuse such numbers; a motion built in code still reaches the pre-flight.
    import robopose.config.animation_file as animation_file
    from robopose.motion import Animation, Interpolation, Keyframe, PartialPose, Timeline

    arm = load_arm(OMX)
    keys = [Keyframe(0.0, PartialPose(arm.tree, {"joint1": 0.0}), Interpolation.SMOOTH),
            Keyframe(1.0, PartialPose(arm.tree, {"joint1": 1.0e308})),
            Keyframe(2.0, PartialPose(arm.tree, {"joint1": -1.0e308}))]
    built = Animation(OMX, Timeline(arm.tree, keys))
    monkeypatch.setattr(animation_file, "load_animation", lambda path, arm=None: built)
    assert main(["check", str(OMX), "built-in-code.yaml"]) == 1
    out = capsys.readouterr().out
    assert "joint1: acceleration is not a finite number (inf) from 0.010 s" in out
    assert "joint1: velocity is not a finite number (-inf) from " in out
    assert "ok:" not in out and "collisions: not checked (the motion is not finite)" in out
