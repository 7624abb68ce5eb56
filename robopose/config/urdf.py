"""URDF import: the kinematics of a ``<robot>`` as a :class:`~robopose.model.JointTree`.

Revolute, continuous, prismatic and fixed joints are read with their origin, axis and limits.
Fixed joints are merged into the joint above them (their transform folds into the origins of
the joints below), and every link without a child joint becomes an effector named after the
link. Mimic joints and other joint types are refused with the file and line.
"""

from __future__ import annotations

import math
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robopose.errors import ConfigError, ModelError
from robopose.model import Effector, Joint, JointKind, JointTree
from robopose.model.transforms import matrix_rpy, origin_transform

_KINDS = {
    "revolute": JointKind.REVOLUTE,
    "continuous": JointKind.REVOLUTE,
    "prismatic": JointKind.PRISMATIC,
    "fixed": JointKind.FIXED,
}


@dataclass
class _Element:
    tag: str
    attrs: dict[str, str]
    line: int
    children: list[_Element] = field(default_factory=list)

    def find(self, tag: str) -> _Element | None:
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list[_Element]:
        return [c for c in self.children if c.tag == tag]


def _parse_xml(text: str, file: str) -> _Element:
    """Parse XML into elements that remember their line (ElementTree forgets it)."""
    parser = xml.parsers.expat.ParserCreate()
    stack: list[_Element] = []
    root: list[_Element] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        element = _Element(tag, attrs, parser.CurrentLineNumber)
        (stack[-1].children if stack else root).append(element)
        stack.append(element)

    def end(tag: str) -> None:
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise ConfigError(f"XML: {xml.parsers.expat.ErrorString(exc.code)}",
                          file=file, line=exc.lineno) from None
    if not root or root[0].tag != "robot":
        raise ConfigError("expected a <robot> element", file=file, line=1)
    return root[0]


class _Reader:
    def __init__(self, file: str) -> None:
        self.file = file

    def error(self, element: _Element, message: str) -> ConfigError:
        name = element.attrs.get("name")
        key = f"{element.tag} {name!r}" if name else element.tag
        return ConfigError(message, file=self.file, line=element.line, key=key)

    def floats(self, element: _Element, attr: str, default: str, owner: _Element) -> tuple:
        text = element.attrs.get(attr, default) if element is not None else default
        try:
            values = tuple(float(v) for v in text.split())
        except ValueError:
            raise self.error(owner, f"{attr}: expected numbers, got {text!r}") from None
        if len(values) != 3:
            raise self.error(owner, f"{attr}: expected 3 numbers, got {len(values)}")
        return values

    def number(self, element: _Element, attr: str, owner: _Element) -> float:
        text = element.attrs.get(attr)
        if text is None:
            raise self.error(owner, f"<{element.tag}> needs the attribute {attr!r}")
        try:
            return float(text)
        except ValueError:
            raise self.error(owner, f"{attr}: expected a number, got {text!r}") from None


def parse_urdf(text: str, file: str = "<string>") -> tuple[str, JointTree]:
    """The robot's name and joint tree from URDF text."""
    robot = _parse_xml(text, file)
    reader = _Reader(file)
    links = {link.attrs.get("name"): link for link in robot.findall("link")}
    joints = robot.findall("joint")
    by_parent: dict[str, list[_Element]] = {}
    children: set[str] = set()
    for element in joints:
        name = element.attrs.get("name")
        if not name:
            raise reader.error(element, "a joint needs a name")
        kind = element.attrs.get("type")
        if kind not in _KINDS:
            raise reader.error(
                element, f"unsupported joint type {kind!r}; supported: {', '.join(_KINDS)}"
            )
        if element.find("mimic") is not None:
            raise reader.error(element, "mimic joints are not supported")
        parent, child = element.find("parent"), element.find("child")
        if parent is None or child is None:
            raise reader.error(element, "a joint needs <parent link=...> and <child link=...>")
        for end in (parent, child):
            if end.attrs.get("link") not in links:
                raise reader.error(
                    element, f"unknown link {end.attrs.get('link')!r}; links: {', '.join(links)}"
                )
        if child.attrs["link"] in children:
            raise reader.error(element, f"link {child.attrs['link']!r} has two parent joints")
        children.add(child.attrs["link"])
        by_parent.setdefault(parent.attrs["link"], []).append(element)
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise ConfigError(
            f"expected one root link, found {len(roots)}: {', '.join(roots) or '(none)'}",
            file=file, line=robot.line,
        )

    out_joints: list[Joint] = []
    out_effectors: list[Effector] = []

    def visit(link: str, owner: str | None, to_link: np.ndarray) -> None:
        below = by_parent.get(link, [])
        if not below and owner is not None:
            out_effectors.append(Effector(link, owner, tuple(to_link[:3, 3])))
        for element in below:
            origin = element.find("origin")
            xyz = reader.floats(origin, "xyz", "0 0 0", element)
            rpy = reader.floats(origin, "rpy", "0 0 0", element)
            placed = to_link @ origin_transform(xyz, rpy)
            child = element.find("child").attrs["link"]
            urdf_kind = element.attrs["type"]
            if urdf_kind == "fixed":
                visit(child, owner, placed)
                continue
            axis_el = element.find("axis")
            axis = reader.floats(axis_el, "xyz", "1 0 0", element)
            lower, upper = -math.inf, math.inf
            if urdf_kind != "continuous":
                limit = element.find("limit")
                if limit is None:
                    raise reader.error(element, f"a {urdf_kind} joint needs <limit lower upper>")
                lower = reader.number(limit, "lower", element)
                upper = reader.number(limit, "upper", element)
            try:
                joint = Joint(
                    element.attrs["name"], owner, _KINDS[urdf_kind], axis,
                    tuple(placed[:3, 3]), matrix_rpy(placed[:3, :3]), lower, upper,
                )
            except ModelError as exc:
                raise reader.error(element, str(exc)) from None
            out_joints.append(joint)
            visit(child, joint.name, np.eye(4))

    visit(roots[0], None, np.eye(4))
    if not out_joints:
        raise ConfigError("the robot has no movable joints", file=file, line=robot.line)
    try:
        tree = JointTree(out_joints, out_effectors)
    except ModelError as exc:
        raise ConfigError(str(exc), file=file, line=robot.line) from None
    return robot.attrs.get("name", Path(file).stem), tree


def load_urdf(path: str | Path) -> tuple[str, JointTree]:
    """The robot's name and joint tree from a URDF file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror or exc}", file=str(path)) from None
    return parse_urdf(text, str(path))
