"""The ``collision:`` section of an arm config → :class:`~robopose.model.collision_spec.CollisionSpec`.

Layout (lengths in [m], angles in [rad]; see docs/configs.md and docs/collisions.md)::

    collision:
      radius: 0.015                 # default capsule radius of every link
      radii: {joint4: 0.02}         # per link (the base link is ``base``)
      floor: 0.0                    # floor height in the base frame; false: no floor
      shapes:                       # replace a link's default capsules
        gripper:
          - {type: sphere, center: [0, 0, 0], radius: 0.02}
          - {type: capsule, from: [0, 0, 0], to: [0.05, 0, 0], radius: 0.01}
          - {type: box, size: [0.04, 0.02, 0.02], xyz: [0.02, 0, 0], rpy: [0, 0, 0]}
      keep_out:
        table_edge: {size: [0.6, 0.05, 0.05], xyz: [0.3, 0.2, 0.0], rpy: [0, 0, 0]}
      allowed:
        - {pair: [joint1, floor], reason: turns on the base plate}
"""

from __future__ import annotations

from robopose.config.limits import MAX_ANGLE, MAX_LENGTH
from robopose.config.source import Document, Node
from robopose.errors import ModelError
from robopose.model import JointTree
from robopose.model.collision_spec import (
    AllowedPair,
    Box,
    Capsule,
    CollisionSpec,
    KeepOut,
    Shape,
    Sphere,
)

SECTION_KEYS = ("radius", "radii", "floor", "shapes", "keep_out", "allowed")
# shape type -> (required keys besides ``type``, optional keys)
_SHAPE_KEYS = {
    "sphere": (("radius",), ("center",)),
    "capsule": (("radius", "from", "to"), ()),
    "box": (("size",), ("xyz", "rpy")),
}


def _triple(node: Node, bound: float) -> tuple[float, float, float]:
    x, y, z = node.as_floats(3, bound=bound)
    return (x, y, z)


def _point(node: Node) -> tuple[float, float, float]:
    return _triple(node, MAX_LENGTH)


def _radius(node: Node) -> float:
    return node.as_float(positive=True, bound=MAX_LENGTH)


def _box(node: Node) -> Box:
    size = _triple(node["size"], MAX_LENGTH)
    for k, value in enumerate(size):
        if not value > 0:
            raise node["size"][k].error(f"expected a positive length, got {value:g}")
    xyz = _point(node["xyz"]) if node.has("xyz") else (0.0, 0.0, 0.0)
    rpy = _triple(node["rpy"], MAX_ANGLE) if node.has("rpy") else (0.0, 0.0, 0.0)
    return Box(size, xyz, rpy)


def _shape(node: Node) -> Shape:
    if not isinstance(node.value, dict) or "type" not in node.value:
        node.mapping(required=("type",))  # says what is wrong
    kind = node["type"].as_str(tuple(_SHAPE_KEYS))
    required, optional = _SHAPE_KEYS[kind]
    node.mapping(required=("type", *required), optional=optional)
    if kind == "sphere":
        center = _point(node["center"]) if node.has("center") else (0.0, 0.0, 0.0)
        return Sphere(_radius(node["radius"]), center)
    if kind == "capsule":
        return Capsule(_radius(node["radius"]), _point(node["from"]), _point(node["to"]))
    return _box(node)


def _link(name: str, node: Node, links: tuple[str, ...]) -> str:
    if name not in links:
        raise node.error(f"unknown link {name!r}; links: {', '.join(links)}")
    return name


def parse_collision(node: Node, tree: JointTree) -> CollisionSpec:
    """Build the spec from the ``collision:`` mapping, every complaint at its own line."""
    node.mapping(optional=SECTION_KEYS)
    links = CollisionSpec().link_names(tree)
    radius = _radius(node["radius"]) if node.has("radius") else CollisionSpec.radius
    radii = tuple((_link(k, v, links), _radius(v)) for k, v in node["radii"].items()) if node.get(
        "radii") else ()
    floor: float | None = 0.0
    if node.has("floor"):
        value = node["floor"]
        off = value.value is False or value.value is None  # `floor: false`: no floor
        floor = None if off else value.as_float(bound=MAX_LENGTH)
    shapes = []
    if node.get("shapes"):
        for link, items in node["shapes"].items():
            shapes.append((_link(link, items, links), tuple(_shape(n) for n in items.list())))
    boxes = []
    if node.get("keep_out"):
        for name, box in node["keep_out"].items():
            if name in links or name == "floor":
                raise box.error(f"keep-out box {name!r} has the name of a link or the floor")
            box.mapping(required=("size",), optional=("xyz", "rpy"))
            boxes.append(KeepOut(name, _box(box)))
    bodies = (*links, *(["floor"] if floor is not None else []), *(b.name for b in boxes))
    allowed = []
    for item in node["allowed"].list() if node.get("allowed") else []:
        item.mapping(required=("pair",), optional=("reason",))
        pair = item["pair"]
        if not isinstance(pair.value, list) or len(pair.value) != 2:
            raise pair.error("expected two names: [link, link or world body]")
        first, second = (pair[k].as_str() for k in (0, 1))
        for k, name in enumerate((first, second)):
            if name not in bodies:
                raise pair[k].error(f"unknown link or world body {name!r}; known: {', '.join(bodies)}")
        reason = item["reason"].as_str() if item.get("reason") else ""
        allowed.append(AllowedPair(first, second, reason))
    try:
        return CollisionSpec(radius, radii, tuple(shapes), floor, tuple(boxes), tuple(allowed))
    except ModelError as exc:
        raise node.error(str(exc)) from None


def _numbers(values) -> list[float]:
    return [round(float(v), 12) for v in values]


def collision_to_data(spec: CollisionSpec) -> dict:
    """The spec as plain data in the ``collision:`` layout (for saving an arm)."""
    data: dict = {"radius": spec.radius}
    if spec.link_radii:
        data["radii"] = dict(spec.link_radii)
    data["floor"] = False if spec.floor is None else spec.floor
    if spec.shapes:
        out = {}
        for link, shapes in spec.shapes:
            items = []
            for shape in shapes:
                if isinstance(shape, Sphere):
                    items.append({"type": "sphere", "center": _numbers(shape.center), "radius": shape.radius})
                elif isinstance(shape, Capsule):
                    items.append({"type": "capsule", "from": _numbers(shape.start),
                                  "to": _numbers(shape.end), "radius": shape.radius})
                else:
                    items.append({"type": "box", "size": _numbers(shape.size),
                                  "xyz": _numbers(shape.xyz), "rpy": _numbers(shape.rpy)})
            out[link] = items
        data["shapes"] = out
    if spec.boxes:
        data["keep_out"] = {b.name: {"size": _numbers(b.box.size), "xyz": _numbers(b.box.xyz),
                                     "rpy": _numbers(b.box.rpy)} for b in spec.boxes}
    if spec.allowed:
        data["allowed"] = [{"pair": [p.first, p.second], **({"reason": p.reason} if p.reason else {})}
                           for p in spec.allowed]
    return data


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def _is_filler(line: str) -> bool:
    """Blank or comment-only."""
    return not line.strip() or line.lstrip().startswith("#")


def _flow_item(pair: AllowedPair) -> str:
    reason = pair.reason.replace("\\", "\\\\").replace('"', '\\"')
    return f'- {{pair: [{pair.first}, {pair.second}], reason: "{reason}"}}'


def add_allowed_pairs(text: str, doc: Document, pairs: list[AllowedPair], note: str) -> str:
    """``text`` (parsed as ``doc``) with ``pairs`` appended to ``collision.allowed`` (the block is
    created at the end of the ``collision:`` section when missing), headed by the comment
    ``note``. Every other line stays as written."""
    lines = text.splitlines()
    if ("collision",) not in doc.lines:
        raise doc.root.error("no collision: section to add allowed pairs to; add one first "
                             "(see docs/collisions.md)")
    head = doc.lines[("collision",)] - 1
    if lines[head].split(":", 1)[1].split("#", 1)[0].strip():
        raise doc.root["collision"].error("the collision: section is written in flow style "
                                          "({...}); write it as a block to add allowed pairs")
    end = head + 1
    while end < len(lines) and (_is_filler(lines[end]) or _indent(lines[end]) > 0):
        end += 1
    while end > head + 1 and _is_filler(lines[end - 1]):
        end -= 1  # comments and blank lines after the section stay where they are
    body = [k for k in range(head + 1, end) if not _is_filler(lines[k])]
    key_indent = _indent(lines[body[0]]) if body else 2
    if ("collision", "allowed") in doc.lines:
        key = doc.lines[("collision", "allowed")] - 1
        rest = lines[key].split(":", 1)[1].split("#", 1)[0].strip()
        if rest not in ("", "[]"):
            raise doc.root["collision"]["allowed"].error(
                "the allowed: list is written in flow style ([...]); write it as a block")
        stop = key + 1
        while stop < end and (_is_filler(lines[stop]) or _indent(lines[stop]) > _indent(lines[key])
                              or lines[stop].lstrip().startswith("- ")):
            stop += 1
        while stop > key + 1 and _is_filler(lines[stop - 1]):
            stop -= 1
        items = [k for k in range(key + 1, stop) if lines[k].lstrip().startswith("- ")]
        item_indent = _indent(lines[items[0]]) if items else _indent(lines[key]) + 2
        if rest == "[]":
            lines[key] = lines[key].replace("[]", "", 1).rstrip()
        insert, new = stop, []
    else:
        item_indent = key_indent + 2
        insert, new = end, [" " * key_indent + "allowed:"]
    pad = " " * item_indent
    new += [pad + f"# {line}" for line in note.splitlines()]
    new += [pad + _flow_item(p) for p in pairs]
    lines[insert:insert] = new
    return "\n".join(lines) + "\n"
