"""Animation files (YAML, format versions 1 and 2) → :class:`~robopose.motion.Animation`, and back.

Layout (angles [rad], lengths [m], times [s], slopes [rad/s or m/s])::

    version: 2                               # 1: the same without tangents
    arm: ../configs/openmanipulator_x.yaml   # the arm config, relative to this file
    loop: forever                            # or a play count: 1 (the default), 3, ...
    markers: {raise: 0.9, lower: 8.1}        # version 2: named times [s]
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
        tangents:                            # version 2: joints not listed are auto_clamped
          joint1: {mode: free, in: 0.2, out: -0.4}
          joint2: {mode: aligned, slope: 0.3}
          joint3: {mode: vector}

Version 2 added key tangents, key paths (``path:``, straight-line segments) and markers
(:mod:`robopose.config.animation_markers`); a version-1 file loads as it always did (every
tangent auto-clamped, every segment joint by joint). A save writes the lowest version that
holds the animation, never lower than the file already says: a version-1 file stays version
1 until a tangent, a path or a marker is saved into it (so the robopose that wrote it can
still read it), and a version 3 file is refused, naming what this robopose reads.

Every key is checked: unknown keys, unknown joint or pose names (listed against the known
ones) and out-of-order key frames are errors located at ``file:line: key``. Saving writes
the keys in this order, one pose per line, so a change shows up as a small diff.
"""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import yaml

from robopose.config.animation_markers import MARKERS_VERSION, markers_data, parse_markers
from robopose.config.arm_file import load_arm
from robopose.config.limits import (
    MAX_ANIMATION_TIME,
    MAX_FORMAT_VERSION,
    MAX_LOOP_COUNT,
    MAX_VALUE,
)
from robopose.config.path_file import PATHS_VERSION, add_path_data, parse_paths
from robopose.config.source import Document, Node
from robopose.errors import ModelError, WrongFileKind
from robopose.model import Arm, JointTree
from robopose.motion import (
    Animation,
    Interpolation,
    Keyframe,
    Loop,
    PartialPose,
    PoseLibrary,
    Tangent,
    TangentMap,
    TangentMode,
    Timeline,
)
from robopose.motion.timeline import MIN_SEGMENT

FORMAT_VERSION = 2  # the newest version this robopose reads and writes
TANGENTS_VERSION = 2  # the first version with key tangents
_TOP = ("version", "arm", "loop", "markers", "poses", "keyframes")
_KEY_FIELDS = ("time", "pose", "interpolation", "hold", "tangents", "path")
_INTERPOLATIONS = tuple(i.value for i in Interpolation)
_MODES = tuple(m.value for m in TangentMode)
# [rad/s or m/s] a tangent slope: joint values within ±1e6 over segments of at least 1 µs
MAX_SLOPE = MAX_VALUE / MIN_SEGMENT
_SLOPE_FIELDS = {TangentMode.AUTO_CLAMPED: (), TangentMode.VECTOR: (),
                 TangentMode.FREE: ("in", "out"), TangentMode.ALIGNED: ("slope",)}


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


def _tangent(node: Node) -> Tangent:
    if isinstance(node.value, dict):
        mode = TangentMode(node.mapping(required=("mode",), optional=("in", "out", "slope"))[
            "mode"].as_str(_MODES))
        fields = _SLOPE_FIELDS[mode]
        node.mapping(required=("mode", *fields))  # exactly the slopes of the mode
        slopes = [node[f].as_float(bound=MAX_SLOPE) for f in fields]
    else:
        raise node.error(f"expected a mapping such as {{mode: free, in: 0.2, out: -0.4}}, "
                         f"got {node.value!r}")
    if mode is TangentMode.FREE:
        return Tangent.free(*slopes)
    if mode is TangentMode.ALIGNED:
        return Tangent.aligned(slopes[0])
    return Tangent(mode)


def _tangents(tree: JointTree, pose: PartialPose, node: Node, version: int) -> TangentMap:
    """A key's ``tangents:``: joint → tangent, each joint one the key sets."""
    if version < TANGENTS_VERSION:
        raise node.error(f"key tangents need version {TANGENTS_VERSION}; this file says version "
                         f"{version} (write version: {TANGENTS_VERSION})")
    tangents = {}
    for joint, value in node.items():
        if joint not in tree:
            raise value.error(f"unknown joint {joint!r}; the arm's joints: {', '.join(tree.names)}")
        if joint not in pose:
            leader = tree.leader_of(joint)
            why = (f"it follows {leader!r} (a mimic joint), whose tangents shape it" if leader
                   else f"the key's pose sets {', '.join(pose) or 'none'}")
            raise value.error(f"joint {joint!r} has no key here to shape: {why}")
        tangents[joint] = _tangent(value)
    return TangentMap(tangents)


def _keyframes(tree: JointTree, library: PoseLibrary, node: Node | None,
               version: int = FORMAT_VERSION) -> list[Keyframe]:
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
        tangents = TangentMap()
        if item.has("tangents"):
            resolved = library[pose] if isinstance(pose, str) else pose
            tangents = _tangents(tree, resolved, item["tangents"], version)
        keys.append(Keyframe(time, pose, interpolation, hold, tangents))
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
    version = file_version(root["version"])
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
    keys = _keyframes(tree, library, root.get("keyframes"), version)
    try:
        timeline = Timeline(tree, keys, library)
    except ModelError as exc:
        raise root["keyframes"].error(str(exc)) from None
    paths = parse_paths(tree, root.get("keyframes"), version)
    markers = parse_markers(root.get("markers"), version)
    return Animation(arm_path, timeline, _loop(root.get("loop")), source=Path(doc.file), paths=paths,
                     markers=markers)


def file_version(node: Node) -> int:
    """The ``version:`` of an animation file, one this robopose reads (1 … FORMAT_VERSION)."""
    version = node.as_int(minimum=0, maximum=MAX_FORMAT_VERSION)
    reads = f"robopose {_installed_version()} reads animation versions 1 to {FORMAT_VERSION}"
    if version > FORMAT_VERSION:
        raise node.error(f"version {version} is newer than this robopose reads: {reads} "
                         f"(2 added key tangents, paths and markers); open it with the robopose "
                         f"that wrote it")
    if version < 1:
        raise node.error(f"unsupported version {version}; {reads}")
    return version


def _installed_version() -> str:
    try:
        return metadata.version("robopose")
    except metadata.PackageNotFoundError:  # run from a source tree that is not installed
        return "(this copy)"


def required_version(animation: Animation) -> int:
    """The lowest file version that holds ``animation``: 2 when a key has a stored tangent or a
    path, or the animation has markers."""
    if any(key.tangents for key in animation.timeline.keys):
        return TANGENTS_VERSION
    if animation.paths:
        return PATHS_VERSION
    if animation.markers:
        return MARKERS_VERSION
    return 1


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
    """Poses and tangents as one-line mappings; everything else in block style."""


def _represent_dict(dumper: yaml.SafeDumper, data: dict):
    flow = bool(data) and (all(isinstance(v, float) for v in data.values())
                           or ("mode" in data and all(isinstance(v, (float, str)) for v in data.values())))
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


_Dumper.add_representer(dict, _represent_dict)


def tangent_data(tangent: Tangent) -> dict:
    """A tangent in the file layout: ``{mode: free, in: …, out: …}``, ``{mode: aligned,
    slope: …}`` or ``{mode: vector}``."""
    data: dict = {"mode": tangent.mode.value}
    if tangent.mode is TangentMode.FREE:
        data["in"], data["out"] = tangent.in_slope, tangent.out_slope
    elif tangent.mode is TangentMode.ALIGNED:
        data["slope"] = tangent.in_slope
    return data


def animation_to_data(animation: Animation, version: int | None = None) -> dict:
    """The animation as plain data in the file layout, keys in a fixed order; ``version``
    defaults to the lowest that holds it (:func:`required_version`)."""
    timeline = animation.timeline
    version = required_version(animation) if version is None else version
    data: dict = {"version": version, "arm": animation.arm_path.as_posix()}
    data["loop"] = "forever" if animation.loop.forever else animation.loop.count
    if animation.markers:  # left out when there are none, so older files save as they were
        data["markers"] = markers_data(animation.markers)
    data["poses"] = {name: pose.as_dict() for name, pose in timeline.library.items()}
    keys = []
    for key in timeline.keys:
        entry: dict = {"time": key.time}
        entry["pose"] = key.pose if isinstance(key.pose, str) else key.pose.as_dict()
        entry["interpolation"] = key.interpolation.value
        if key.hold:
            entry["hold"] = key.hold
        if key.tangents:
            entry["tangents"] = {j: tangent_data(key.tangents[j]) for j in timeline.tree.names
                                 if j in key.tangents}
        keys.append(entry)
    add_path_data(keys, animation.paths)
    data["keyframes"] = keys
    return data


def dump_animation(animation: Animation) -> str:
    """The animation as file text (YAML). Floats are written exactly (shortest repr)."""
    return yaml.dump(animation_to_data(animation), Dumper=_Dumper, sort_keys=False,
                     allow_unicode=True, width=4096)
