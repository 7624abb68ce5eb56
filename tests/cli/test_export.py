import numpy as np
import pytest

from robopose.cli.main import main
from robopose.config.export import read_csv, read_json
from tests.helpers import CONFIGS, ROOT

CONFIG = str(CONFIGS / "openmanipulator_x.yaml")
WAVE = str(ROOT / "examples" / "omx_wave.yaml")


@pytest.mark.parametrize(("suffix", "reader"), [(".csv", read_csv), (".json", read_json)])
def test_export_writes_every_joint_at_the_rate(tmp_path, suffix, reader, capsys):
    out = tmp_path / f"wave{suffix}"
    assert main(["export", CONFIG, WAVE, "--out", str(out), "--rate", "50"]) == 0
    traj = reader(out)
    assert traj.names == ("joint1", "joint2", "joint3", "joint4", "gripper", "gripper_sub")
    assert traj.units == ("rad", "rad", "rad", "rad", "m", "m")
    assert np.allclose(np.diff(traj.times), 1 / 50)
    assert "wrote" in capsys.readouterr().out


def test_export_refuses_an_unknown_format(tmp_path, capsys):
    assert main(["export", CONFIG, WAVE, "--out", str(tmp_path / "x.txt")]) == 2
    assert "must end in .csv or .json" in capsys.readouterr().err


def test_export_into_a_missing_directory_names_it(tmp_path, capsys):
    out = tmp_path / "no" / "x.csv"
    assert main(["export", CONFIG, WAVE, "--out", str(out)]) == 2
    assert f"no such directory '{tmp_path / 'no'}'" in capsys.readouterr().err
