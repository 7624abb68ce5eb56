import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.config.export import (
    Trajectory,
    export_trajectory,
    read_csv,
    read_json,
    to_csv,
    write_csv,
    write_json,
)
from robopose.errors import ConfigError
from tests.motion.support import TREE, timelines


@given(timelines(), st.sampled_from([10.0, 33.0]), st.sampled_from(["csv", "json"]))
def test_sampled_timelines_round_trip_exactly(tmp_path_factory, tl, rate, kind):
    times, q = tl.sample_uniform(rate)
    path = tmp_path_factory.mktemp("x") / f"t.{kind}"
    written = export_trajectory(path, TREE, times, q)
    back = (read_csv if kind == "csv" else read_json)(path)
    assert back == written and np.array_equal(back.q, q) and np.array_equal(back.times, times)


def test_csv_header_has_units():
    traj = Trajectory.of(TREE, [0.0, 0.5], np.array([[0.0, 0.1, 0.02, 0.3], [1.0, 1.1, 0.05, 1.3]]))
    lines = to_csv(traj).splitlines()
    assert lines[0] == "time [s],shoulder [rad],elbow [rad],lift [m],wrist [rad]"
    assert lines[2] == "0.5,1.0,1.1,0.05,1.3"


def test_json_layout(tmp_path):
    traj = Trajectory.of(TREE, [0.0], np.zeros((1, 4)))
    write_json(traj, tmp_path / "t.json")
    doc = json.loads((tmp_path / "t.json").read_text())
    assert doc["format"] == "robopose-trajectory" and doc["version"] == 1
    assert doc["columns"][0] == {"name": "time", "unit": "s"}
    assert doc["columns"][3] == {"name": "lift", "unit": "m"}
    assert doc["data"] == [[0.0, 0.0, 0.0, 0.0, 0.0]]


def test_bad_files_are_located(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time [s],elbow [rad]\n0.0,1.0\n0.1,oops\n")
    with pytest.raises(ConfigError, match=r"bad.csv:3: elbow: expected a number, got 'oops'"):
        read_csv(bad)
    bad.write_text("t,elbow [rad]\n")
    with pytest.raises(ConfigError, match="not 'name \\[unit\\]'"):
        read_csv(bad)
    bad.write_text("elbow [rad],time [s]\n")
    with pytest.raises(ConfigError, match="first column must be 'time"):
        read_csv(bad)
    js = tmp_path / "bad.json"
    js.write_text('{"format": "robopose-trajectory", "version": 1, '
                  '"columns": [{"name": "time", "unit": "s"}], "data": [[0.0], [true]]}')
    with pytest.raises(ConfigError, match=r"data\[1\]: expected finite numbers"):
        read_json(js)
    js.write_text("{nope")
    with pytest.raises(ConfigError, match=r"bad\.json:1: JSON syntax"):
        read_json(js)
    with pytest.raises(ConfigError, match=r"use a \.csv or \.json"):
        export_trajectory(tmp_path / "t.txt", TREE, [0.0], np.zeros((1, 4)))


def test_writes_are_atomic(tmp_path):
    traj = Trajectory.of(TREE, [0.0], np.zeros((1, 4)))
    write_csv(traj, tmp_path / "t.csv")
    write_csv(traj, tmp_path / "t.csv")
    assert [p.name for p in tmp_path.iterdir()] == ["t.csv"]
