"""Animation files (YAML, format version 1) → :class:`~robopose.motion.Animation`, and back.

Layout (angles [rad], lengths [m], times [s])::

    version: 1
    arm: ../configs/openmanipulator_x.yaml   # the arm config, relative to this file
    loop: forever                            # or a play count: 1 (the default), 3, ...
    poses:                                   # the pose library: full or masked poses
      up: {joint1: 0.0, joint2: -0.5, joint3: 0.2, joint4: 0.3, gripper: 0.0}
      open: {gripper: 0.019}
    keyframes:
      - time: 0.0
        pose: up                             # a library pose by name ...
        interpolation: smooth                # step | linear | smooth | ease (default smooth)
      - time: 1.5
        pose: {joint1: 0.6}                  # ... or an inline (masked) pose
        hold: 0.5                            # stay 0.5 s before moving on (default 0)

Every key is checked: unknown keys, unknown joint or pose names (listed against the known
ones) and out-of-order key frames are errors located at ``file:line: key``. Saving writes
the keys in this order, one pose per line, so a change shows up as a small diff.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from robopose.config.arm_file import load_arm
from robopose.config.limits import (
    MAX_ANIMATION_TIME,
    MAX_FORMAT_VERSION,
    MAX_LOOP_COUNT,
    MAX_VALUE,
)
from robopose.config.source import Document, Node
from robopose.errors import ModelError, WrongFileKind
from robopose.model import Arm, JointTree
from robopose.motion import Animation, Interpolation, Keyframe, Loop, PartialPose, PoseLibrary, Timeline
from robopose.motion.timeline import MIN_SEGMENT

FORMAT_VERSION = 1
_TOP = ("version", "arm", "loop", "poses", "keyframes")
_KEY_FIELDS = ("time", "pose", "interpolation", "hold")
_INTERPOLATIONS = tuple(i.value for i in Interpolation)


def _pose(tree: JointTree, node: Node) -> PartialPose:
    values = {}
    for joint, value in node.items():
        if joint not in tree:
            raise value.error(f"unknown joint {joint!r}; the arm's joints: {', '.join(tree.names)}")
        leader = tree.leader_of(joint)
        if leader is not None:  # a follower's value comes from its leader
            raise value.error(f"joint {joint!r} follows {leader!r} (a mimic joint) and cannot be "
                              f"keyed; key {leader!r} instead")
        values[joint] = value.as_float(bound=MAX_VALUE)
    if not values:
        raise node.error("a pose sets at least one joint")
    return PartialPose(tree, values)


def _loop(node: Node | None) -> Loop:
    if node is None:
        return Loop()
    if isinstance(node.value, str):
        if node.value != "forever":
            raise node.error(f"expected a play count ≥ 1 or 'forever', got {node.value!r}")
        return Loop.infinite()
    return Loop(node.as_int(minimum=1, maximum=MAX_LOOP_COUNT))


def _keyframes(tree: JointTree, library: PoseLibrary, node: Node | None) -> list[Keyframe]:
    keys: list[Keyframe] = []
    for item in node.list() if node is not None else []:
        item.mapping(required=("time", "pose"), optional=_KEY_FIELDS[2:])
        time = item["time"].as_float(minimum=0.0, maximum=MAX_ANIMATION_TIME)
        pose_node = item["pose"]
        if isinstance(pose_node.value, str):
            if pose_node.value not in library:
                known = ", ".join(library) or "(none)"
                raise pose_node.error(f"unknown pose {pose_node.value!r}; poses: {known}")
            pose: PartialPose | str = pose_node.value
        else:
            pose = _pose(tree, pose_node)
        interpolation = Interpolation(item["interpolation"].as_str(_INTERPOLATIONS)) if item.has(
            "interpolation") else Interpolation.SMOOTH
        hold = item["hold"].as_float(minimum=0.0, maximum=MAX_ANIMATION_TIME) if item.has(
            "hold") else 0.0
        if time + hold > MAX_ANIMATION_TIME:
            raise item["hold"].error(f"time {time:g} s + hold {hold:g} s ends after "
                                     f"{MAX_ANIMATION_TIME:g} s (about 116 days), the longest animation")
        if keys and time < keys[-1].departure + MIN_SEGMENT:
            prev = keys[-1]
            raise item["time"].error(
                f"{time:g} s must come after the previous key frame's time {prev.time:g} s "
                f"+ hold {prev.hold:g} s"
            )
        keys.append(Keyframe(time, pose, interpolation, hold))
    return keys


def _animation_root(doc: Document) -> Node:
    """The checked top level of an animation file; an arm config given by mistake says so."""
    root = doc.root
    if isinstance(root.value, dict) and ("joints" in root.value or "urdf" in root.value):
        raise WrongFileKind("this is an arm config, not an animation (it has 'joints' or 'urdf')",
                            file=doc.file, line=root.line, expected="animation")
    return root.mapping(required=("version", "arm"), optional=_TOP[2:])


def parse_animation(doc: Document, arm: Arm | None = None) -> Animation:
    """Build an :class:`Animation` from a parsed file; ``arm`` None loads the file's ``arm:``."""
    root = _animation_root(doc)
    version = root["version"].as_int(minimum=0, maximum=MAX_FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise root["version"].error(f"unsupported version {version}; this robopose reads {FORMAT_VERSION}")
    arm_node = root["arm"]
    arm_path = Path(arm_node.as_str())
    if arm is None:
        resolved = arm_path if arm_path.is_absolute() else Path(doc.file).parent / arm_path
        if not resolved.exists():  # anything else there is refused by the reader, by name
            raise arm_node.error(f"arm config not found: {resolved}")
        arm = load_arm(resolved)
    tree = arm.tree
    poses = {}
    if root.get("poses"):
        for name, node in root["poses"].items():
            poses[name] = _pose(tree, node)
    library = PoseLibrary(tree, poses)
    keys = _keyframes(tree, library, root.get("keyframes"))
    try:
        timeline = Timeline(tree, keys, library)
    except ModelError as exc:
        raise root["keyframes"].error(str(exc)) from None
    return Animation(arm_path, timeline, _loop(root.get("loop")), source=Path(doc.file))


def load_animation(path: str | Path, arm: Arm | None = None) -> Animation:
    """Load an animation file; with ``arm`` None, its arm is loaded from the ``arm:`` path."""
    return parse_animation(Document.load(path), arm)


def load_animation_and_arm(path: str | Path) -> tuple[Animation, Arm]:
    """Load an animation file and the arm config it names."""
    doc = Document.load(path)
    arm_node = _animation_root(doc)["arm"]
    arm_path = Path(arm_node.as_str())
    resolved = arm_path if arm_path.is_absolute() else Path(doc.file).parent / arm_path
    if not resolved.exists():
        raise arm_node.error(f"arm config not found: {resolved}")
    arm = load_arm(resolved)
    return parse_animation(doc, arm), arm


# -- writing -------------------------------------------------------------------------------------


class _Dumper(yaml.SafeDumper):
    """Poses as one-line mappings; everything else in block style."""


def _represent_dict(dumper: yaml.SafeDumper, data: dict):
    flow = bool(data) and all(isinstance(v, float) for v in data.values())
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


_Dumper.add_representer(dict, _represent_dict)


def animation_to_data(animation: Animation) -> dict:
    """The animation as plain data in the file layout, keys in a fixed order."""
    timeline = animation.timeline
    data: dict = {"version": FORMAT_VERSION, "arm": animation.arm_path.as_posix()}
    data["loop"] = "forever" if animation.loop.forever else animation.loop.count
    data["poses"] = {name: pose.as_dict() for name, pose in timeline.library.items()}
    keys = []
    for key in timeline.keys:
        entry: dict = {"time": key.time}
        entry["pose"] = key.pose if isinstance(key.pose, str) else key.pose.as_dict()
        entry["interpolation"] = key.interpolation.value
        if key.hold:
            entry["hold"] = key.hold
        keys.append(entry)
    data["keyframes"] = keys
    return data


def dump_animation(animation: Animation) -> str:
    """The animation as file text (YAML). Floats are written exactly (shortest repr)."""
    return yaml.dump(animation_to_data(animation), Dumper=_Dumper, sort_keys=False,
                     allow_unicode=True, width=4096)
