"""Saving an arm into its config file without rewriting what the user wrote.

``save_arm(arm, path)`` (:mod:`robopose.config.arm_file`) comes here. Into an existing
config, the arm's data is first reconciled with the file (:func:`~robopose.config.roundtrip.
reconcile`): the arm the file loads as is compared with the arm being saved, and every part
they agree on is written as the file states it. So:

- limits stay the limits the user wrote, not the ones in force (a joint's limits narrowed by
  its servo's reach load as ``3.1400586728019073`` and are written back as ``3.14159``);
- a normalised axis, a default left out (``type``, ``direction``, ``offset``, ``bus``), a
  number written ``0.30`` stay as they are;
- a config built on ``urdf:`` keeps its ``urdf:`` while the kinematics are unchanged; once a
  structure edit changes them, the joints are written inline (and ``urdf:`` goes);
- a joint renamed in the editor (same parent, kind, axis and origin, new name; also when
  joints were added or removed in the same session) is renamed in place in its joint entry,
  its ``parent:`` references, its servo, its poses and collision entries.

The result is merged into the file's text (:mod:`robopose.config.yaml_merge`) and checked to
load back as the arm before the file is replaced.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from robopose.config.arm_dump import arm_to_data, dump_arm
from robopose.config.arm_file import parse_arm
from robopose.config.roundtrip import reconcile, write_merged
from robopose.config.source import Document
from robopose.config.yaml_text import YamlText
from robopose.errors import ConfigError
from robopose.model import Arm, JointTree


def _pose_defaults_left_out(data: dict, raw: Any, renames: dict[str, str]) -> None:
    """Joints a file's pose left out (at 0) stay left out of that pose."""
    if not isinstance(raw, dict) or not isinstance(raw.get("poses"), dict):
        return
    inverse = {v: k for k, v in renames.items()}
    for name, pose in (data.get("poses") or {}).items():
        written = raw["poses"].get(name)
        if not isinstance(written, dict) or not isinstance(pose, dict):
            continue
        for joint in [j for j, v in pose.items() if v == 0 and not isinstance(v, bool)]:
            if joint not in written and inverse.get(joint, joint) not in written:
                del pose[joint]


def _written_limits_kept(new: dict, old: dict, old_arm: Arm, arm: Arm,
                         renames: dict[str, str]) -> None:
    """A renamed joint whose limits in force are what its limits as loaded give under its
    servo gets the loaded data's limits, so that :func:`reconcile` keeps the file's own
    (:meth:`Arm.limits_to_write` knows the joint by its old name only)."""
    inverse = {v: k for k, v in renames.items()}
    written = {name: (lower, upper) for name, lower, upper, _, _ in old_arm.written_limits}
    old_entries = {e["name"]: e for e in old.get("joints", [])}
    for entry in new.get("joints", []):
        was = inverse.get(entry["name"])
        if was is None or "limits" not in entry or was not in written or was not in old_entries:
            continue
        servo = arm.servo(entry["name"])
        in_force = servo.narrow(*written[was]) if servo is not None else written[was]
        if [float(v) for v in in_force] == entry["limits"]:
            entry["limits"] = old_entries[was]["limits"]


def joint_renames(old: JointTree, new: JointTree) -> dict[str, str]:
    """Joints renamed between two trees: a joint gone from ``new`` and one added to it with the
    same (renamed) parent, kind, axis and origin, when exactly one added joint fits."""
    gone = [j for j in old.joints if j.name not in new]
    added = [j for j in new.joints if j.name not in old]
    renames: dict[str, str] = {}
    for joint in gone:  # tree order: a parent's rename is known before its children's
        parent = renames.get(joint.parent, joint.parent) if joint.parent is not None else None
        fits = [n for n in added if n.name not in renames.values() and n.parent == parent
                and (n.kind, n.axis, n.origin_xyz, n.origin_rpy)
                == (joint.kind, joint.axis, joint.origin_xyz, joint.origin_rpy)]
        if len(fits) == 1:
            renames[joint.name] = fits[0].name
    return renames


def arm_file_data(arm: Arm, doc: YamlText, base_dir: Path) -> tuple[Any, dict[str, str]]:
    """The data the config ``doc`` should hold to describe ``arm``, reconciled with what the
    file says (see the module), and the joint renames to make in place."""
    new = arm_to_data(arm)
    raw = doc.data
    try:
        old_arm = parse_arm(Document(doc.text, doc.file), base_dir)
    except ConfigError:  # not an arm config (any more): its values are merged as they are
        return new, {}
    old = arm_to_data(old_arm)
    renames = joint_renames(old_arm.tree, arm.tree)
    _written_limits_kept(new, old, old_arm, arm, renames)
    data = reconcile(new, old, raw, renames)
    if not isinstance(data, dict):
        return new, renames
    if "joints" in data and "urdf" in data:  # the URDF's kinematics no longer hold
        del data["urdf"]
        data["effectors"] = new["effectors"]
        if "collision" in new:
            data["collision"] = new["collision"]
    _pose_defaults_left_out(data, raw, renames)
    return data, renames


def _in_force(arm: Arm) -> dict:
    """The arm's data with the limits in force (two files may write a joint's limits
    differently, ``3.14159`` or the ``3.1400586728019073`` its servo narrows it to, and load
    as the same arm)."""
    return arm_to_data(replace(arm, written_limits=()))


def save_arm(arm: Arm, path: str | Path) -> Arm:
    """Write ``arm`` to ``path`` atomically and return it with ``source`` set to ``path``.

    A new file gets the full layout (joints inline, also for an arm imported from URDF); an
    existing one is edited in place as the module says. The text is checked to load back
    before anything is written; an existing file that does not parse is refused at its line.
    """
    path = Path(path)
    fresh = dump_arm(arm)
    # never write what cannot be read back; a merged text must load as the fresh one does
    expected = _in_force(parse_arm(Document(fresh, str(path)), path.parent))

    def verify(text: str) -> None:
        if _in_force(parse_arm(Document(text, str(path)), path.parent)) != expected:
            raise ValueError("the merged text does not load back as the arm")

    write_merged(path, fresh, lambda doc: arm_file_data(arm, doc, path.parent), verify)
    return replace(arm, source=path)
