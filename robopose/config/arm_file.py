"""Arm config files (YAML, format version 1) → :class:`~robopose.model.Arm`
(:mod:`robopose.config.arm_dump` writes one).

Layout (every angle in [rad], every length in [m])::

    version: 1
    name: My arm
    joints:                      # or   urdf: my_arm.urdf   (relative to this file)
      - {name: shoulder, type: revolute, axis: [0, 0, 1], xyz: [0, 0, 0.05], limits: [-2, 2]}
      - {name: elbow, parent: shoulder, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-2, 2]}
    effectors:
      - {name: tip, joint: elbow, point: [0.1, 0, 0], axis: [1, 0, 0]}   # axis / rpy: optional frame
    servos:
      shoulder: {id: 1, model: XL430-W250, direction: 1, offset: 0.0, max_velocity: 2.0}
    bus: {port: null, baudrate: 1000000, protocol: 2}
    mirror:
      - {left: l_arm, right: r_arm, sign: -1}
    poses:
      home: {shoulder: 0.0, elbow: 0.5}

Each joint's limits in the resulting tree are its own limits intersected with its servo's
``limits`` and with what the servo model can physically reach.
"""

from __future__ import annotations

from pathlib import Path

from robopose.config.arm_dump import FORMAT_VERSION
from robopose.config.collision_file import parse_collision
from robopose.config.limits import (
    MAX_ACCELERATION,
    MAX_ANGLE,
    MAX_AXIS,
    MAX_BAUD_RATE,
    MAX_FORMAT_VERSION,
    MAX_LENGTH,
    MAX_RATIO,
    MAX_VALUE,
    MAX_VELOCITY,
)
from robopose.config.source import Document, Node
from robopose.config.urdf_collision import load_urdf_robot, with_urdf_shapes
from robopose.config.xacro_args import xacro_arguments
from robopose.errors import ConfigError, ModelError, WrongFileKind
from robopose.model import (
    Arm,
    BusSpec,
    Effector,
    Joint,
    JointKind,
    JointTree,
    Mimic,
    MirrorPair,
    Pose,
    ServoSpec,
)
from robopose.model.servo_registers import HOMING_OFFSET_RANGE, OPERATING_MODES, ServoRegisters

_TOP = ("name", "joints", "urdf", "xacro_args", "effectors", "servos", "bus", "mirror", "poses",
        "collision")
_JOINT_KEYS = ("name", "parent", "type", "axis", "xyz", "rpy", "limits", "mimic")
_SERVO_KEYS = ("id", "model", "direction", "offset", "ratio", "limits", "max_velocity",
               "max_acceleration", "registers")
_REGISTER_KEYS = ("homing_offset", "reverse", "operating_mode")


def _located(node: Node, build):
    """Run ``build()``, turning a :class:`ModelError` into a :class:`ConfigError` at ``node``."""
    try:
        return build()
    except ModelError as exc:
        raise node.error(str(exc)) from None


def _three(node: Node, bound: float) -> tuple[float, float, float]:
    x, y, z = node.as_floats(3, bound=bound)
    return x, y, z


def _amended(node: Node, effector: Effector) -> Effector:
    """``effector`` (imported from a URDF link) with what ``node`` sets: its ``point`` [m],
    ``axis`` or ``rpy`` [rad]; ``joint``, if given, must be the joint the URDF puts it on."""
    node.mapping(required=("name",), optional=("joint", "point", "axis", "rpy"))
    if node.has("joint") and node["joint"].as_str() != effector.joint:
        raise node["joint"].error(f"effector {effector.name!r} comes from the URDF, on joint "
                                  f"{effector.joint!r}; an entry for it may set point, axis or "
                                  "rpy, not move it to another joint")
    point = _three(node["point"], MAX_LENGTH) if node.has("point") else effector.point
    axis = _three(node["axis"], MAX_AXIS) if node.has("axis") else effector.axis
    rpy = _three(node["rpy"], MAX_ANGLE) if node.has("rpy") else effector.rpy
    return _located(node, lambda: Effector(effector.name, effector.joint, point, axis, rpy))


def _limits(node: Node, allow_inf: bool, bound: float = MAX_VALUE) -> tuple[float, float]:
    lo, hi = node.as_floats(2, allow_inf=allow_inf, bound=bound)
    if lo > hi:
        raise node.error(f"lower limit {lo:g} is above upper limit {hi:g}")
    return lo, hi


def _joint(node: Node) -> Joint:
    node.mapping(required=("name",), optional=_JOINT_KEYS[1:])
    name = node["name"].as_str()
    kind = JointKind(node["type"].as_str(tuple(k.value for k in JointKind))) if node.has(
        "type") else JointKind.REVOLUTE
    parent = node["parent"].as_str() if node.get("parent") else None
    fields: dict = {"name": name, "parent": parent, "kind": kind}
    for key, attr, bound in (("axis", "axis", MAX_AXIS), ("xyz", "origin_xyz", MAX_LENGTH),
                             ("rpy", "origin_rpy", MAX_ANGLE)):
        if node.has(key):
            fields[attr] = node[key].as_floats(3, bound=bound)
    if kind is not JointKind.FIXED:
        if not node.has("limits"):
            raise node.error(f"a {kind.value} joint needs limits: [lower, upper]")
        fields["lower"], fields["upper"] = _limits(
            node["limits"], allow_inf=kind is JointKind.REVOLUTE,
            bound=MAX_LENGTH if kind is JointKind.PRISMATIC else MAX_VALUE,
        )
    if node.get("mimic"):  # mimic: {joint: LEADER, multiplier: M, offset: O}
        mimic = node["mimic"].mapping(required=("joint",), optional=("multiplier", "offset"))
        leader = mimic["joint"].as_str()
        gain = mimic["multiplier"].as_float(bound=MAX_VALUE) if mimic.has("multiplier") else 1.0
        offset = mimic["offset"].as_float(bound=MAX_VALUE) if mimic.has("offset") else 0.0
        fields["mimic"] = _located(mimic["multiplier"] if mimic.has("multiplier") else mimic,
                                   lambda: Mimic(leader, gain, offset))
    return _located(node, lambda: Joint(**fields))


def _servo(joint: str, node: Node) -> ServoSpec:
    node.mapping(required=("id", "model"), optional=_SERVO_KEYS[2:])
    fields: dict = {
        "joint": joint,
        "id": node["id"].as_int(minimum=0, maximum=252),
        "model": node["model"].as_str(),
    }
    if node.has("direction"):
        fields["direction"] = node["direction"].as_int(choices=(1, -1))
    if node.has("offset"):
        fields["offset"] = node["offset"].as_float(bound=MAX_ANGLE)
    if node.has("ratio"):
        fields["ratio"] = node["ratio"].as_float(minimum=1 / MAX_RATIO, bound=MAX_RATIO)
    if node.has("limits"):
        fields["limits"] = _limits(node["limits"], allow_inf=False)
    for key, bound in (("max_velocity", MAX_VELOCITY), ("max_acceleration", MAX_ACCELERATION)):
        if node.has(key):
            fields[key] = node[key].as_float(positive=True, bound=bound)
    if node.has("registers"):
        fields["registers"] = _registers(node["registers"])
    return _located(node, lambda: ServoSpec(**fields))


def _registers(node: Node) -> ServoRegisters:
    """``registers: {homing_offset: TICKS, reverse: BOOL, operating_mode: 3|4|5}``."""
    node.mapping(optional=_REGISTER_KEYS)
    fields: dict = {}
    if node.has("homing_offset"):
        fields["homing_offset"] = node["homing_offset"].as_int(
            minimum=-HOMING_OFFSET_RANGE, maximum=HOMING_OFFSET_RANGE)
    if node.has("reverse"):
        fields["reverse"] = node["reverse"].as_bool()
    if node.has("operating_mode"):
        fields["operating_mode"] = node["operating_mode"].as_int(choices=tuple(OPERATING_MODES))
    return _located(node, lambda: ServoRegisters(**fields))


def _narrowed(tree: JointTree, servos: list[tuple[Node, ServoSpec]]) -> JointTree:
    """The tree with each servo-driven joint's limits intersected with the servo's."""
    for node, servo in servos:
        joint = tree.joint(servo.joint)
        lo, hi = servo.joint_range()
        if servo.limits is not None:
            lo, hi = max(lo, servo.limits[0]), min(hi, servo.limits[1])
        lo, hi = max(lo, joint.lower), min(hi, joint.upper)
        if lo > hi:
            raise node.error(
                f"joint limits [{joint.lower:g}, {joint.upper:g}] and the servo's reachable "
                f"range do not overlap"
            )
        if (lo, hi) != (joint.lower, joint.upper):
            tree = _located(node, lambda t=tree, j=joint, lo=lo, hi=hi: t.replace_joint(
                j.name, lower=lo, upper=hi))
    return tree


def _check_servo_map(servos: list[tuple[Node, ServoSpec]], bus: BusSpec) -> None:
    """Unique IDs and one protocol on the bus, each complaint at the servo's own line."""
    users: dict[int, str] = {}
    for node, servo in servos:
        if servo.id in users:
            raise node["id"].error(
                f"servo id {servo.id} is used by joints {users[servo.id]!r} and {servo.joint!r}"
            )
        users[servo.id] = servo.joint
        protocol = servo.servo_model.protocol
        if protocol != bus.protocol:
            raise node["model"].error(
                f"servo {servo.id} ({servo.model}) speaks protocol {protocol}, "
                f"the bus is protocol {bus.protocol}"
            )


def _pose(tree: JointTree, node: Node) -> Pose:
    values = {}
    for joint, value_node in node.items():
        if joint not in tree:
            raise value_node.error(f"unknown joint {joint!r}; joints: {', '.join(tree.names)}")
        index = tree.index(joint)
        value = value_node.as_float()
        if not tree.lower[index] - 1e-9 <= value <= tree.upper[index] + 1e-9:
            raise value_node.error(
                f"{value:g} is outside the limits [{tree.lower[index]:g}, {tree.upper[index]:g}]"
            )
        values[joint] = value
    return tree.pose(values)


def parse_arm(doc: Document, base_dir: Path | None = None) -> Arm:
    """Build an :class:`Arm` from a parsed arm config; ``base_dir`` resolves ``urdf:`` paths."""
    root = doc.root
    if isinstance(root.value, dict) and "keyframes" in root.value and "joints" not in root.value:
        named = root.value.get("arm")  # an animation given by mistake says so, and whose arm
        raise WrongFileKind("this is an animation, not an arm config (it has 'keyframes')",
                            file=doc.file, line=root["keyframes"].line, expected="arm config",
                            arm=str(Path(doc.file).parent / named) if isinstance(named, str)
                            else None)
    root.mapping(required=("version",), optional=_TOP)
    version = root["version"].as_int(minimum=0, maximum=MAX_FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise root["version"].error(f"unsupported version {version}; this robopose reads {FORMAT_VERSION}")
    if root.has("joints") == root.has("urdf"):
        raise root.error("give exactly one of 'joints' (inline kinematics) or 'urdf' (a file)")
    base_dir = base_dir if base_dir is not None else Path(doc.file).parent
    effectors: list[Effector] = []
    if root.has("urdf"):
        urdf_node = root["urdf"]
        urdf_path = base_dir / urdf_node.as_str()
        try:
            urdf = load_urdf_robot(urdf_path, xacro_arguments(root, urdf_path))
            urdf_name, urdf_tree = urdf.name, urdf.tree
        except ConfigError as exc:
            if exc.line is not None:  # a problem inside the URDF: reported where it is
                raise
            raise urdf_node.error(f"{urdf_path}: {exc.detail}") from None
        joints = list(urdf_tree.joints)
        effectors = list(urdf_tree.effectors)
        default_name = urdf_name
    else:
        joints = [_joint(n) for n in root["joints"].list(min_length=1)]
        default_name = Path(doc.file).stem
    effector_nodes = root["effectors"].list() if root.get("effectors") else []
    imported = {e.name: k for k, e in enumerate(effectors)}  # a URDF's leaf links
    for node in effector_nodes:
        name = node["name"].as_str() if node.has("name") else None
        if name in imported:  # amends what the URDF gave: its frame, or its point
            effectors[imported[name]] = _amended(node, effectors[imported[name]])
            continue
        node.mapping(required=("name", "joint"), optional=("point", "axis", "rpy"))
        point = node["point"].as_floats(3, bound=MAX_LENGTH) if node.has("point") else (0.0, 0.0, 0.0)
        axis = node["axis"].as_floats(3, bound=MAX_AXIS) if node.has("axis") else None
        rpy = node["rpy"].as_floats(3, bound=MAX_ANGLE) if node.has("rpy") else None
        effectors.append(_located(node, lambda n=node, p=point, a=axis, r=rpy: Effector(
            n["name"].as_str(), n["joint"].as_str(), p, a, r)))
    try:
        tree = JointTree(joints, effectors)
    except ModelError as exc:  # at the follower's mimic: when a mimic is at fault, else at joints
        followers = {n["name"].value: n["mimic"] for n in root["joints"].list()
                     if n.get("mimic")} if root.has("joints") else {}
        where = (followers.get(exc.subject) or root["joints"]) if root.has("joints") else root["urdf"]
        raise where.error(str(exc)) from None

    servos: list[tuple[Node, ServoSpec]] = []
    if root.get("servos"):
        for joint, node in root["servos"].items():
            if joint not in tree:
                raise node.error(f"unknown joint {joint!r}; joints: {', '.join(tree.names)}")
            if not tree.joint(joint).movable:
                raise node.error(f"joint {joint!r} is fixed and cannot have a servo")
            servos.append((node, _servo(joint, node)))
    written = {j.name: (j.lower, j.upper) for j in tree.joints if j.movable}
    tree = _narrowed(tree, servos)

    bus = BusSpec()
    if root.get("bus"):
        node = root["bus"].mapping(optional=("port", "baudrate", "protocol"))
        baudrate = node["baudrate"].as_int(minimum=1, maximum=MAX_BAUD_RATE) if node.has(
            "baudrate") else 1_000_000
        _located(node["baudrate"], lambda: BusSpec(baudrate=baudrate))
        bus = _located(node, lambda: BusSpec(
            port=node["port"].as_str() if node.get("port") else None,
            baudrate=baudrate,
            protocol=node["protocol"].as_int(choices=(1, 2)) if node.has("protocol") else 2,
        ))
    _check_servo_map(servos, bus)

    mirror = []
    for node in root["mirror"].list() if root.get("mirror") else []:
        node.mapping(required=("left", "right"), optional=("sign",))
        pair = MirrorPair(node["left"].as_str(), node["right"].as_str(),
                          node["sign"].as_int(choices=(1, -1)) if node.has("sign") else -1)
        for side in ("left", "right"):
            if getattr(pair, side) not in tree:
                raise node[side].error(
                    f"unknown joint {getattr(pair, side)!r}; joints: {', '.join(tree.names)}"
                )
        mirror.append(pair)

    poses = []
    if root.get("poses"):
        for name, node in root["poses"].items():
            poses.append((name, _pose(tree, node)))

    collision = parse_collision(root["collision"], tree) if root.get("collision") else None
    if root.has("urdf"):
        collision = with_urdf_shapes(collision, urdf)
    name = root["name"].as_str() if root.get("name") else default_name
    return _located(root.get("servos") or root, lambda: Arm(
        name, tree, tuple(s for _, s in servos), bus, tuple(mirror), tuple(poses),
        Path(doc.file), collision, written_limits=tuple(
            (j.name, *written[j.name], j.lower, j.upper) for j in tree.joints if j.name in written),
    ))


def load_arm(path: str | Path) -> Arm:
    """Load an arm from a YAML config, or just its kinematics from a ``.urdf`` file."""
    path = Path(path)
    if path.suffix.lower() in (".urdf", ".xacro"):
        urdf = load_urdf_robot(path)
        return Arm(urdf.name, urdf.tree, source=path, collision=with_urdf_shapes(None, urdf))
    return parse_arm(Document.load(path))
