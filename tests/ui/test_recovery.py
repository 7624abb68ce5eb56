"""The recovery file round trip, with the real config writer and reader."""

import pytest

from robopose.config import dump_arm, parse_arm
from robopose.config.source import Document as Source
from robopose.errors import ConfigError
from robopose.ui import recovery
from robopose.ui.state import Target


def parse(text):
    return parse_arm(Source(text, "<test>"))


def test_round_trip(figure_state, tmp_path):
    doc = figure_state.doc
    doc = doc.__class__(doc.arm, doc.tree.pose(waist=0.3, l_elbow=-0.5),
                        (Target("l_hand", (0.1, 0.2, 0.0), 2.0),))
    path = tmp_path / "sub" / "rec.yaml"
    recovery.write_atomic(path, recovery.encode(doc, dump_arm))
    back = recovery.decode(path.read_text(), parse)
    assert back.pose == doc.pose and back.targets == doc.targets
    assert back.tree == doc.tree and back.arm.poses == doc.arm.poses
    assert [p.name for p in path.parent.iterdir()] == ["rec.yaml"]  # no temporary left


def test_damaged_files_raise_config_errors():
    with pytest.raises(ConfigError, match="not a robopose recovery file"):
        recovery.decode("just text", parse)
    with pytest.raises(ConfigError, match="damaged"):
        recovery.decode("version: 1\n", parse)


def test_recovery_path(tmp_path):
    assert recovery.recovery_path(tmp_path / "arm.yaml", "x") == tmp_path / ".arm.recovery.yaml"
    assert recovery.recovery_path(None, "x").name == "x.recovery.yaml"
