"""URDF ``<collision>`` elements → collision shapes of the arm's links.

Each URDF link belongs to one robopose link: the joint whose child it is, or, through fixed
joints (which the importer merges), the joint above them; the root link and everything fixed
to it is the base link. A collision element's ``<origin>`` and the merged fixed transforms
carry its shape into that link's frame.

- ``<sphere radius>``: a sphere, exact.
- ``<box size>``: a box, exact.
- ``<cylinder radius length>``: the capsule whose segment is the cylinder's axis, of the
  cylinder's radius. It holds the cylinder and reaches ``radius`` beyond each flat end (the
  half-spheres), never less: a conservative bound.
- ``<mesh filename scale>``: when the file is found and is an STL, a capsule bounding its
  vertices (scaled), with a warning that it is a bound; otherwise the link keeps its default
  capsules, with a warning naming the file and line.

``package://name/path`` is found by walking up from the URDF's folder to a folder called
``name`` (for an expanded xacro, also by the package search of :mod:`robopose.config.packages`);
``file://`` and plain paths are absolute or relative to the URDF's folder.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from robopose.config.files import read_text
from robopose.config.limits import MAX_ANGLE, MAX_LENGTH
from robopose.config.packages import PackageIndex
from robopose.config.stl import bounding_capsule, read_stl
from robopose.config.urdf import UrdfReader, build_tree
from robopose.config.urdf_xml import Element, parse_xml
from robopose.config.xacro_expand import expand, is_xacro
from robopose.errors import ConfigError, ModelError
from robopose.model import JointTree
from robopose.model.collision_spec import (
    Box,
    Capsule,
    CollisionSpec,
    Shape,
    Sphere,
    base_link_name,
)
from robopose.model.transforms import matrix_rpy, origin_transform

MAX_SCALE = 1e6  # any component of a mesh's ``scale``


@dataclass(frozen=True)
class UrdfRobot:
    """A URDF's robot: name, joint tree, collision shapes per link (robopose link names, in
    link order; only links with collision elements) and warnings about approximations."""

    name: str
    tree: JointTree
    shapes: tuple[tuple[str, tuple[Shape, ...]], ...]
    warnings: tuple[str, ...]


def _positive(reader: UrdfReader, element: Element, attr: str, owner: Element) -> float:
    value = reader.number(element, attr, owner, MAX_LENGTH)
    if not value > 0:
        raise reader.error(element, f"{element.tag} {attr}: expected a positive length [m], "
                           f"got {element.attrs[attr][:60]!r}", owner)
    return value


def _mesh_path(filename: str, folder: Path, packages: PackageIndex | None = None) -> Path | None:
    """The file a mesh ``filename`` names, or None when it cannot be found."""
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://"):].partition("/")
        for parent in (folder, *folder.parents):
            if parent.name == package:
                return parent / rest
        found = packages.find(package) if packages is not None else None
        return found / rest if found is not None else None
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    path = Path(filename)
    return path if path.is_absolute() else folder / path


class _Shapes:
    """Reads the collision elements of one URDF file."""

    def __init__(self, reader: UrdfReader, folder: Path, packages: PackageIndex | None) -> None:
        self.reader, self.folder, self.packages = reader, folder, packages
        self.warnings: list[str] = []

    def where(self, element: Element) -> str:
        return f"{element.file or self.reader.file}:{element.line}"

    def shape(self, collision: Element, link: Element, to_link: np.ndarray) -> Shape | None:
        """The shape of one ``<collision>`` in its robopose link's frame (None: default)."""
        reader = self.reader
        origin = collision.find("origin")
        xyz = reader.floats(origin, "xyz", "0 0 0", link, MAX_LENGTH)
        rpy = reader.floats(origin, "rpy", "0 0 0", link, MAX_ANGLE)
        placed = to_link @ origin_transform(xyz, rpy)
        geometry = collision.find("geometry")
        kinds = [c for c in geometry.children] if geometry is not None else []
        if len(kinds) != 1:
            raise reader.error(geometry or collision, "a <collision> needs a <geometry> with one "
                               "of <box>, <cylinder>, <sphere> or <mesh>", link)
        g = kinds[0]
        if g.tag == "sphere":
            return Sphere(_positive(reader, g, "radius", link), tuple(placed[:3, 3]))
        if g.tag == "box":
            size = reader.floats(g, "size", "", link, MAX_LENGTH)
            if not all(v > 0 for v in size):
                raise reader.error(g, f"box size: expected 3 positive lengths [m], got "
                                   f"{g.attrs.get('size', '')[:60]!r}", link)
            return Box(size, tuple(placed[:3, 3]), matrix_rpy(placed[:3, :3]))
        if g.tag == "cylinder":
            radius = _positive(reader, g, "radius", link)
            half = 0.5 * _positive(reader, g, "length", link)
            ends = placed @ np.array([[0, 0, -half, 1.0], [0, 0, half, 1.0]]).T
            return Capsule(radius, tuple(ends[:3, 0]), tuple(ends[:3, 1]))
        if g.tag == "mesh":
            return self.mesh(g, link, placed)
        raise reader.error(g, f"unsupported collision geometry <{g.tag}>; supported: box, "
                           "cylinder, sphere, mesh", link)

    def mesh(self, g: Element, link: Element, placed: np.ndarray) -> Capsule | None:
        reader = self.reader
        filename = g.attrs.get("filename", "")
        if not filename.strip():
            raise reader.error(g, "<mesh> needs a filename=\"...\" attribute", link)
        scale = np.array(reader.floats(g, "scale", "1 1 1", link, MAX_SCALE))
        name = link.attrs["name"]
        path = _mesh_path(filename, self.folder, self.packages)
        fallback = (f"{self.where(g)}: link {name!r}: mesh {filename!r} {{}}; the link keeps "
                    "its default capsules")
        if path is None:
            self.warnings.append(fallback.format("not found (no folder of that package name "
                                                 "above the URDF)"))
            return None
        if path.suffix.lower() != ".stl":
            self.warnings.append(fallback.format(f"({path}) is not an STL file"))
            return None
        try:
            vertices = read_stl(path) * scale
        except ConfigError as exc:
            self.warnings.append(fallback.format(f"cannot be used ({exc})"))
            return None
        start, end, radius = bounding_capsule(vertices)
        ends = placed[:3, :3] @ np.stack([start, end]).T + placed[:3, 3:4]
        self.warnings.append(f"{self.where(g)}: link {name!r}: mesh {filename!r} is checked as "
                             f"a capsule bounding its {len(vertices):,} vertices (radius "
                             f"{radius * 1000:.1f} mm): a bound, larger than the mesh")
        return Capsule(radius, tuple(ends[:, 0]), tuple(ends[:, 1]))


def parse_urdf_robot(text: str, file: str = "<string>", folder: Path | None = None) -> UrdfRobot:
    """Kinematics and collision shapes from URDF text; ``folder`` resolves mesh files
    (default: the file's folder)."""
    return robot_from_element(parse_xml(text, file, "robot"), file,
                              folder if folder is not None else Path(file).parent)


def robot_from_element(robot: Element, file: str, folder: Path,
                       packages: PackageIndex | None = None) -> UrdfRobot:
    """:func:`parse_urdf_robot` of a parsed ``<robot>``; ``packages`` finds the packages of
    ``package://`` mesh names (default: folders of that name above ``folder``)."""
    reader = UrdfReader(file)
    name, tree, frames = build_tree(robot, reader)
    reader_shapes = _Shapes(reader, folder, packages)
    base = base_link_name(tree)
    by_link: dict[str, list[Shape]] = {}
    defaults: set[str] = set()
    for link in robot.findall("link"):
        owner, to_link = frames.get(link.attrs["name"], (None, np.eye(4)))
        for collision in link.findall("collision"):
            try:
                shape = reader_shapes.shape(collision, link, to_link)
            except ModelError as exc:
                raise reader.error(collision, str(exc), link) from None
            if shape is None:
                defaults.add(owner or base)
            else:
                by_link.setdefault(owner or base, []).append(shape)
    order = (base, *tree.names)
    # A link with a mesh that could not be used keeps its default capsules, not a subset.
    shapes = tuple((k, tuple(by_link[k])) for k in order if k in by_link and k not in defaults)
    return UrdfRobot(name, tree, shapes, tuple(reader_shapes.warnings))


def load_xacro_robot(path: Path, args: Mapping[str, str] | None = None) -> UrdfRobot:
    """:func:`robot_from_element` of a xacro file expanded with ``args``
    (:mod:`robopose.config.xacro_expand`). Errors point at the xacro source's file and line;
    one that may come from a package that was not found says so."""
    expansion = expand(path, args)
    try:
        robot = parse_xml(expansion.text, f"{path} (expanded)", "robot")
        expansion.locate(robot)
        return robot_from_element(robot, str(path), path.parent, PackageIndex(path.parent))
    except ConfigError as exc:
        # What a left-out include can cause: a reference to something it would have defined.
        if not expansion.missing or not re.search(r"unknown|root link|no movable", exc.detail):
            raise
        raise ConfigError(exc.detail + expansion.note(), file=exc.file, line=exc.line,
                          key=exc.key) from None


def load_urdf_robot(path: str | Path, xacro_args: Mapping[str, str] | None = None) -> UrdfRobot:
    """:func:`parse_urdf_robot` of a URDF file (a regular file, size capped), or of a xacro
    file (``.xacro``, ``.urdf.xacro``) expanded with ``xacro_args``."""
    path = Path(path)
    if is_xacro(path):
        return load_xacro_robot(path, xacro_args)
    return parse_urdf_robot(read_text(path), str(path), path.parent)


def with_urdf_shapes(spec: CollisionSpec | None, urdf: UrdfRobot) -> CollisionSpec | None:
    """``spec`` (a config's ``collision:`` section, None when it has none) with the URDF's
    shapes for every link the section gives no shapes of its own. A URDF with collision
    elements and no section gives the defaults (floor at the base, the default radius) with
    its shapes; a URDF without collision elements leaves ``spec`` as it is."""
    if not urdf.shapes and not urdf.warnings:
        return spec
    spec = spec if spec is not None else CollisionSpec()
    own = {link for link, _ in spec.shapes}
    shapes = tuple(item for item in urdf.shapes if item[0] not in own) + spec.shapes
    return replace(spec, shapes=shapes, warnings=spec.warnings + urdf.warnings)
