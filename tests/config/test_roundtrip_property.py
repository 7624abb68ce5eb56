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
from robopose.config.arm_dump import dump_arm
from robopose.config.source import Document
from robopose.model import Arm
from robopose.ui.editor import structure
from tests.config.test_roundtrip import CONFIGS, ROOT, assert_kept, in_force

_SOURCE = {p.name: load_arm(p) for p in CONFIGS}


def _edit(arm: Arm, data: st.DataObject) -> tuple[Arm, dict[str, str]]:
    """Some of: pose values moved within the limits in force, a pose added or dropped, servo
    offsets changed a little, a joint renamed, a joint added."""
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
    edited = replace(arm, poses=tuple(poses), servos=tuple(servos))
    renames = {}
    if data.draw(st.booleans(), label="rename a joint"):
        old = data.draw(st.sampled_from(list(tree.names)))
        edited = structure.rename_joint(edited, old, f"{old}_renamed")
        renames[old] = f"{old}_renamed"
    if data.draw(st.booleans(), label="add a joint"):
        edited = structure.add_child(edited, data.draw(st.sampled_from(list(edited.tree.names))))[0]
    return edited, renames


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(_SOURCE)), st.data())
def test_random_edits_keep_the_file_and_load_back(name: str, data: st.DataObject) -> None:
    with tempfile.TemporaryDirectory() as folder:
        root = Path(folder)
        shutil.copytree(ROOT / "configs", root / "configs")
        path = root / "configs" / name
        before = path.read_text()
        edited, renames = _edit(load_arm(path), data)
        save_arm(edited, path)
        after = path.read_text()
        assert_kept(before, after, renames)
        wanted = parse_arm(Document(dump_arm(edited), str(path)), path.parent)
        assert in_force(load_arm(path)) == in_force(wanted)
        assert not list(path.parent.glob("*.bak"))
