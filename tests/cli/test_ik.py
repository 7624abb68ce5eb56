import pytest

from robopose.cli.ik import TargetError, parse_target
from robopose.cli.main import main
from robopose.config import load_arm
from robopose.model import forward
from robopose.model.kinematics import joint_frames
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


def test_a_direction_beside_a_target_points_the_gripper_down(capsys):
    omx = CONFIGS / "openmanipulator_x.yaml"
    assert main(["ik", str(omx), "--target", "end_effector=0.2,0,0.05",
                 "--direction", "end_effector=0,0,-1"]) == 0
    out = capsys.readouterr().out
    line = next(row for row in out.splitlines() if "reached" in row)
    assert "error 0.000 mm, 0.000° off" in line
    arm = load_arm(omx)
    values = {row.split()[0]: float(row.split()[1]) for row in out.splitlines()
              if row.startswith("  joint")}
    tree = arm.tree
    frames = joint_frames(tree, tree.pose(**values))
    gripper = tree.effector("end_effector")
    axis = frames[tree.index(gripper.joint)][:3, :3] @ gripper.direction
    assert axis == pytest.approx([0.0, 0.0, -1.0], abs=1e-4)  # 5 decimals printed


def test_an_orientation_the_arm_cannot_take_is_a_compromise_that_exits_1(capsys):
    assert main(["ik", str(CONFIGS / "openmanipulator_x.yaml"), "--target",
                 "end_effector=0.2,0.1,0.05", "--rpy", "end_effector=0,1.57,0"]) == 1
    out = capsys.readouterr().out
    assert "NOT converged" in out and "° off" in out
    assert "end_effector: its orientation is not reached; the pose is the best weighted " \
           "compromise" in out


@pytest.mark.parametrize(("words", "error"), [
    (["--direction", "end_effector=0,0,-1"], "go with a --target for the same effector"),
    (["--target", "end_effector=0.2,0,0.05", "--direction", "gripper=0,0,-1"],
     "give its point too (--target gripper=X,Y,Z)"),
    (["--target", "end_effector=0.2,0,0.05", "--direction", "end_effector=0,0,nan"],
     "--direction 'end_effector=0,0,nan': expected EFFECTOR=X,Y,Z (a direction)"),
    (["--target", "end_effector=0.2,0,0.05", "--direction", "end_effector=0,0,-1",
      "--rpy", "end_effector=0,0,0"], "give --direction or --rpy, not both"),
])
def test_bad_orientation_arguments_exit_2_saying_why(capsys, words, error):
    assert main(["ik", str(CONFIGS / "openmanipulator_x.yaml"), *words]) == 2
    assert error in capsys.readouterr().err
