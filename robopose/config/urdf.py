"""URDF import: the kinematics of a ``<robot>`` as a :class:`~robopose.model.JointTree`.

Revolute, continuous, prismatic and fixed joints are read with their origin, axis and limits.
Fixed joints are merged into the joint above them (their transform folds into the origins of
the joints below), and every link without a child joint becomes an effector named after the
link, carrying the link's frame (its ``rpy`` in the owning joint's frame, when the link is turned
from it by fixed joints). ``<mimic joint multiplier offset>`` makes a joint a follower (defaults
1 and 0). Other joint types are refused with the file and line, and so is any
missing name or link reference, and any number that is not finite or beyond a sane bound
(:mod:`robopose.config.limits`). The tree is walked without recursion, so a chain of any
length loads.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from robopose.config.files import read_text
from robopose.config.limits import MAX_ANGLE, MAX_AXIS, MAX_LENGTH, MAX_VALUE
from robopose.config.urdf_xml import Element, parse_xml
from robopose.errors import ConfigError, ModelError
from robopose.model import Effector, Joint, JointKind, JointTree, Mimic
from robopose.model.transforms import Vec3, matrix_rpy, origin_transform

_KINDS = {
    "revolute": JointKind.REVOLUTE,
    "continuous": JointKind.REVOLUTE,
    "prismatic": JointKind.PRISMATIC,
    "fixed": JointKind.FIXED,
}


def _listing(names, limit: int = 10) -> str:
    names = [str(n) for n in names]
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names)} in all)" if len(names) > limit else "") or "(none)"


def _quoted(text: str, limit: int = 40) -> str:
    """An attribute value as written in XML, cut short when long."""
    return text if len(text) <= limit else text[:limit] + "..."


class UrdfReader:
    """Reads the attributes of one description's elements, refusing bad ones at their line."""

    def __init__(self, file: str) -> None:
        self.file = file

    def error(self, element: Element, message: str, owner: Element | None = None,
              attr: str | None = None) -> ConfigError:
        """A ConfigError at ``element``'s own line, keyed by its owning joint or link and,
        for a child element, by the element and the attribute at fault:
        ``joint 'elbow' <limit upper="abc">: upper must be a number``."""
        owner = owner or element
        name = owner.attrs.get("name")
        key = f"{owner.tag} {name!r}" if name else owner.tag
        if element is not owner and attr is not None:
            value = element.attrs.get(attr)
            shown = f' {attr}="{_quoted(value)}"' if value is not None else ""
            key += f" <{element.tag}{shown}>"
        return ConfigError(message, file=element.file or self.file, line=element.line, key=key)

    def name(self, element: Element) -> str:
        name = element.attrs.get("name")
        if not name or not name.strip():
            raise self.error(element, f"a <{element.tag}> needs a name=\"...\" attribute")
        return name

    def link_of(self, end: Element, joint: Element, links: dict[str, Element]) -> str:
        link = end.attrs.get("link")
        if not link:
            raise self.error(end, f"<{end.tag}> needs a link=\"...\" attribute", joint)
        if link not in links:
            raise self.error(end, f"unknown link {link!r}; links: {_listing(links)}", joint,
                             "link")
        return link

    def floats(self, element: Element | None, attr: str, default: str, owner: Element,
               bound: float) -> tuple[float, float, float]:
        """Three numbers from ``element``'s ``attr`` (``default`` when the element or the
        attribute is absent), each finite and within ``±bound``."""
        text = element.attrs.get(attr, default) if element is not None else default
        where = element if element is not None else owner

        def fail(message: str) -> ConfigError:
            return self.error(where, message, owner, attr)

        try:
            values = tuple(float(v) for v in text.split())
        except ValueError:
            raise fail(f"{attr} must be 3 numbers, got {_quoted(text)!r}") from None
        if len(values) != 3:
            raise fail(f"{attr} must be 3 numbers, got {len(values)}")
        if not all(math.isfinite(v) and abs(v) <= bound for v in values):
            raise fail(f"{attr} must be finite numbers within ±{bound:g}")
        return (values[0], values[1], values[2])

    def number(self, element: Element, attr: str, owner: Element, bound: float,
               default: str | None = None) -> float:
        """One number from ``element``'s ``attr`` (required unless ``default`` is given),
        finite and within ``±bound``."""
        text = element.attrs.get(attr, default)
        if text is None:
            raise self.error(element, f"<{element.tag}> needs the attribute {attr!r}", owner)
        try:
            value = float(text)
        except ValueError:
            raise self.error(element, f"{attr} must be a number", owner, attr) from None
        if not (math.isfinite(value) and abs(value) <= bound):
            raise self.error(element, f"{attr} must be a finite number within ±{bound:g}",
                             owner, attr)
        return value

    def axis(self, joint: Element) -> tuple[float, float, float]:
        """A moving joint's axis (default x), refused at ``<axis>`` when it is zero."""
        element = joint.find("axis")
        axis = self.floats(element, "xyz", "1 0 0", joint, MAX_AXIS)
        if not any(axis):
            raise self.error(element or joint, "xyz must not be the zero vector", joint, "xyz")
        return axis

    def limits(self, joint: Element, kind: str) -> tuple[float, float]:
        """A revolute or prismatic joint's ``<limit lower upper>``, checked at ``<limit>``."""
        limit = joint.find("limit")
        if limit is None:
            raise self.error(joint, f"a {kind} joint needs <limit lower upper>")
        bound = MAX_LENGTH if kind == "prismatic" else MAX_VALUE
        lower = self.number(limit, "lower", joint, bound)
        upper = self.number(limit, "upper", joint, bound)
        if lower > upper:
            raise self.error(limit, f"lower {lower:g} is above upper {upper:g}", joint, "lower")
        return lower, upper


def _mimic(joint: Element, reader: UrdfReader, seen: dict[str, tuple[Element, Element]]) -> Mimic | None:
    """A joint's ``<mimic joint multiplier offset>`` (defaults 1 and 0), checked at ``<mimic>``."""
    element = joint.find("mimic")
    if element is None:
        return None
    leader = element.attrs.get("joint", "").strip()
    if not leader:
        raise reader.error(element, "<mimic> needs the attribute 'joint'", joint, "joint")
    multiplier = reader.number(element, "multiplier", joint, MAX_VALUE, default="1")
    if multiplier == 0.0:
        raise reader.error(element, "multiplier must not be 0", joint, "multiplier")
    offset = reader.number(element, "offset", joint, MAX_VALUE, default="0")
    seen[joint.attrs["name"]] = (element, joint)
    return Mimic(leader, multiplier, offset)


def _frame_rpy(to_link: np.ndarray) -> Vec3 | None:
    """The effector frame's rpy [rad] of a link ``to_link`` away from its joint, None if unturned."""
    if np.allclose(to_link[:3, :3], np.eye(3), atol=1e-12):
        return None
    return matrix_rpy(to_link[:3, :3])


def _child_link(joint: Element) -> str:
    """The child link's name of a joint :func:`_structure` has checked."""
    child = joint.find("child")
    assert child is not None
    return child.attrs["link"]


def _structure(robot: Element, reader: UrdfReader) -> tuple[dict[str, list[Element]], str]:
    """Links by name, joints by parent link, and the one root link; every reference checked."""
    links: dict[str, Element] = {}
    for link in robot.findall("link"):
        name = reader.name(link)
        if name in links:
            raise reader.error(link, f"link {name!r} is defined twice (first at line "
                               f"{links[name].line})")
        links[name] = link
    by_parent: dict[str, list[Element]] = {}
    child_of: dict[str, Element] = {}
    joint_names: dict[str, Element] = {}
    for element in robot.findall("joint"):
        name = reader.name(element)
        if name in joint_names:
            raise reader.error(element, f"joint {name!r} is defined twice (first at line "
                               f"{joint_names[name].line})")
        joint_names[name] = element
        kind = element.attrs.get("type")
        if kind not in _KINDS:
            raise reader.error(
                element, f"unsupported joint type {kind!r}; supported: {', '.join(_KINDS)}"
            )
        parent, child = element.find("parent"), element.find("child")
        if parent is None or child is None:
            raise reader.error(element, "a joint needs <parent link=...> and <child link=...>")
        parent_link = reader.link_of(parent, element, links)
        child_link = reader.link_of(child, element, links)
        if child_link in child_of:
            raise reader.error(element, f"link {child_link!r} has two parent joints")
        child_of[child_link] = element
        by_parent.setdefault(parent_link, []).append(element)
    roots = [name for name in links if name not in child_of]
    if len(roots) != 1:
        found = _listing(roots) if roots else "(none: the joints form a cycle)"
        raise ConfigError(f"expected one root link, found {len(roots)}: {found}",
                          file=reader.file, line=robot.line)
    reached, pending = {roots[0]}, [roots[0]]
    while pending:
        for element in by_parent.get(pending.pop(), []):
            child_name = _child_link(element)
            reached.add(child_name)
            pending.append(child_name)
    for child_name, element in child_of.items():
        if child_name not in reached:
            raise reader.error(element, f"joint {element.attrs['name']!r} is not connected to "
                               f"the root link {roots[0]!r} (its links form a cycle)")
    return by_parent, roots[0]


def parse_urdf(text: str, file: str = "<string>") -> tuple[str, JointTree]:
    """The robot's name and joint tree from URDF text."""
    robot = parse_xml(text, file, "robot")
    name, tree, _ = build_tree(robot, UrdfReader(file))
    return name, tree


LinkFrames = dict[str, tuple[str | None, np.ndarray]]


def build_tree(robot: Element, reader: UrdfReader) -> tuple[str, JointTree, LinkFrames]:
    """The robot's name, joint tree, and where each URDF link sits: the joint whose link it
    is part of (None: the base link) and the 4x4 transform from that joint's frame to the
    URDF link's frame (fixed joints merged; the identity for a joint's own child link)."""
    file = reader.file
    by_parent, root = _structure(robot, reader)
    frames: LinkFrames = {root: (None, np.eye(4))}

    out_joints: list[Joint] = []
    out_effectors: list[Effector] = []
    mimics: dict[str, tuple[Element, Element]] = {}  # follower → (<mimic>, its <joint>)
    # Depth first, in document order: each entry is a joint still to place, with the joint
    # that owns its parent link and the transform from that joint's frame to the parent link.
    pending: list[tuple[Element, str | None, np.ndarray]] = [
        (element, None, np.eye(4)) for element in reversed(by_parent.get(root, []))]
    while pending:
        element, owner, to_link = pending.pop()
        origin = element.find("origin")
        xyz = reader.floats(origin, "xyz", "0 0 0", element, MAX_LENGTH)
        rpy = reader.floats(origin, "rpy", "0 0 0", element, MAX_ANGLE)
        placed = to_link @ origin_transform(xyz, rpy)
        child = _child_link(element)
        urdf_kind = element.attrs["type"]
        if urdf_kind == "fixed":
            child_owner, child_to_link = owner, placed
        else:
            axis = reader.axis(element)
            lower, upper = -math.inf, math.inf
            if urdf_kind != "continuous":
                lower, upper = reader.limits(element, urdf_kind)
            mimic = _mimic(element, reader, mimics)
            try:
                joint = Joint(
                    element.attrs["name"], owner, _KINDS[urdf_kind], axis,
                    tuple(placed[:3, 3]), matrix_rpy(placed[:3, :3]), lower, upper, mimic,
                )
            except ModelError as exc:
                raise reader.error(element, str(exc)) from None
            out_joints.append(joint)
            child_owner, child_to_link = joint.name, np.eye(4)
        frames[child] = (child_owner, child_to_link)
        below = by_parent.get(child, [])
        if not below and child_owner is not None:
            try:
                out_effectors.append(Effector(child, child_owner, tuple(child_to_link[:3, 3]),
                                              rpy=_frame_rpy(child_to_link)))
            except ModelError as exc:
                raise reader.error(element, str(exc)) from None
        pending.extend((e, child_owner, child_to_link) for e in reversed(below))

    if not out_joints:
        raise ConfigError("the robot has no movable joints", file=file, line=robot.line)
    try:
        tree = JointTree(out_joints, out_effectors)
    except ModelError as exc:
        if exc.subject in mimics:  # a mimic that names a bad leader: at its <mimic>
            mimic_element, joint_element = mimics[exc.subject]
            raise reader.error(mimic_element, str(exc), joint_element, "joint") from None
        raise ConfigError(str(exc), file=file, line=robot.line) from None
    return robot.attrs.get("name", Path(file).stem), tree, frames


def load_urdf(path: str | Path) -> tuple[str, JointTree]:
    """The robot's name and joint tree from a URDF file (a regular file, size capped)."""
    return parse_urdf(read_text(path), str(path))
