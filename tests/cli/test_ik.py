import pytest

from robopose.cli.ik import TargetError, parse_target
from robopose.cli.main import main
from robopose.config import load_arm
from robopose.model import forward
from tests.helpers import CONFIGS


def test_parse_target():
    assert parse_target("tip=0.2,0,-0.1") == ("tip", (0.2, 0.0, -0.1))
    for bad in ("tip", "tip=1,2", "=1,2,3", "tip=a,b,c"):
        with pytest.raises(TargetError, match="expected EFFECTOR=X,Y,Z"):
            parse_target(bad)


def test_demo_reaches_the_home_pose_targets(capsys):
    assert main(["ik", str(CONFIGS / "openmanipulator_x.yaml")]) == 0
    out = capsys.readouterr().out
    assert "converged" in out and "NOT" not in out


def test_explicit_targets_are_reached(capsys):
    arm = load_arm(CONFIGS / "planar_3link.yaml")
    goal = forward(arm.tree, arm.tree.pose(j1=0.4, j2=-0.7, j3=1.1))["tip"]
    target = ",".join(str(v) for v in goal)
    assert main(["ik", str(CONFIGS / "planar_3link.yaml"), "--target", f"tip={target}"]) == 0
    out = capsys.readouterr().out
    reached = next(line for line in out.splitlines() if "reached" in line)
    assert "error 0.000 mm" in reached


def test_unreachable_target_exits_1(capsys):
    assert main(["ik", str(CONFIGS / "planar_3link.yaml"), "--target", "tip=5,0,0"]) == 1
    assert "NOT converged" in capsys.readouterr().out


def test_unknown_effector_exits_2(capsys):
    assert main(["ik", str(CONFIGS / "planar_3link.yaml"), "--target", "hand=0,0,0"]) == 2
    assert "unknown effector 'hand'; known: tip" in capsys.readouterr().err


def test_steps_runs_plain_sweeps(capsys):
    assert main(["ik", str(CONFIGS / "planar_3link.yaml"), "--steps", "2",
                 "--target", "tip=0.2,0.3,0"]) in (0, 1)
    assert "after 2 iterations" in capsys.readouterr().out


def test_demo_without_a_home_pose_asks_for_targets(capsys):
    assert main(["ik", str(CONFIGS / "openmanipulator_x.urdf")]) == 2
    err = capsys.readouterr().err
    assert "has no 'home' pose for the demo" in err and "effectors: end_effector, gripper" in err


def test_demo_on_the_urdf_config_solves_its_home_pose(capsys):
    assert main(["ik", str(CONFIGS / "openmanipulator_x_urdf.yaml")]) == 0
    out = capsys.readouterr().out
    assert "converged after 0 iterations" not in out and "NOT" not in out


def test_a_tolerance_that_is_not_positive_is_refused(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["ik", str(CONFIGS / "planar_3link.yaml"), "--tol", "-1"])
    assert stop.value.code == 2
    assert "argument --tol: expected a positive number of metres" in capsys.readouterr().err
