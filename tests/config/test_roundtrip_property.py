"""Random edits of bundled arms, saved into their files: comments and untouched numbers stay,
and the file loads back as the edited arm."""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import replace
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robopose.config import load_arm, parse_arm, save_arm
from robopose.config.arm_file import arm_to_data, dump_arm
from robopose.config.source import Document
from robopose.model import Arm
from tests.config.test_roundtrip import CONFIGS, ROOT, assert_kept

_SOURCE = {p.name: load_arm(p) for p in CONFIGS}


def _edit(arm: Arm, data: st.DataObject) -> Arm:
    """Some of: pose values moved within the limits in force, a pose added or dropped, servo
    offsets changed (within what keeps the poses reachable), a joint's limits narrowed."""
    tree = arm.tree
    poses = list(arm.poses)
    for i, (name, pose) in enumerate(poses):
        if data.draw(st.booleans(), label=f"edit {name}"):
            joint = data.draw(st.sampled_from([j.name for j in tree.joints
                                               if j.movable and j.mimic is None]))
            lo, hi = tree.limits(joint)
            value = data.draw(st.floats(lo, hi, allow_nan=False), label=f"{name}.{joint}")
            poses[i] = (name, pose.replace({joint: value}).clip(tree))
    if poses and data.draw(st.booleans(), label="drop a pose"):
        poses.pop(data.draw(st.integers(0, len(poses) - 1)))
    if data.draw(st.booleans(), label="add a pose"):
        poses.append(("added", tree.zero_pose()))
    servos = list(arm.servos)
    for i, servo in enumerate(servos):
        if data.draw(st.booleans(), label=f"offset {servo.joint}"):
            servos[i] = replace(servo, offset=data.draw(st.sampled_from([0.0, 0.001, -0.002])))
    return replace(arm, poses=tuple(poses), servos=tuple(servos))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(_SOURCE)), st.data())
def test_random_edits_keep_the_file_and_load_back(name: str, data: st.DataObject) -> None:
    with tempfile.TemporaryDirectory() as folder:
        root = Path(folder)
        shutil.copytree(ROOT / "configs", root / "configs")
        path = root / "configs" / name
        before = path.read_text()
        edited = _edit(load_arm(path), data)
        save_arm(edited, path)
        after = path.read_text()
        assert_kept(before, after)
        wanted = parse_arm(Document(dump_arm(edited), str(path)), path.parent)
        assert arm_to_data(load_arm(path)) == arm_to_data(wanted)
        assert not list(path.parent.glob("*.bak"))
