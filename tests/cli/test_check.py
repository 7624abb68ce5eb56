import subprocess
import sys

import pytest

from robopose.cli.main import main
from tests.helpers import CONFIGS


@pytest.mark.parametrize("name", ["openmanipulator_x.yaml", "planar_branching.yaml",
                                  "phantomx_pincher.yaml", "openmanipulator_x.urdf"])
def test_check_prints_a_summary_and_exits_0(name, capsys):
    assert main(["check", str(CONFIGS / name)]) == 0
    out = capsys.readouterr().out
    assert "joints:" in out and "effectors:" in out and out.rstrip().endswith("ok")


def test_check_lists_the_servo_map(capsys):
    main(["check", str(CONFIGS / "openmanipulator_x.yaml")])
    out = capsys.readouterr().out
    assert "id  11  XM430-W350  → joint1" in out
    assert "bus: simulated bus, 1000000 bit/s, protocol 2" in out


def test_bad_file_prints_the_located_error_and_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\njoints:\n  - {name: a, axis: [0, 1], limits: [-1, 1]}\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:3: joints[0].axis: expected 3 numbers, got 2" in err
    assert "Traceback" not in err


def test_python_dash_m_runs_the_cli():
    done = subprocess.run([sys.executable, "-m", "robopose", "check", str(CONFIGS / "planar_3link.yaml")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert "Planar 3-link arm" in done.stdout


def test_summary_counts_are_singular_for_one(capsys):
    assert main(["check", str(CONFIGS / "planar_3link.yaml")]) == 0
    assert capsys.readouterr().out.startswith("Planar 3-link arm: 3 joints, 1 effector, 3 servos\n")
