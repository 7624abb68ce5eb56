"""Where a ROS package is, without ROS: ``$(find PKG)`` and ``package://PKG/...`` resolved.

A package is a folder holding a ``package.xml`` whose ``<name>`` is the package's name (the
folder's own name does not matter: ROS repositories often differ). Looked for, in order:

1. the description's own repository: from the file's folder up to the repository root (the
   nearest folder with a ``.git``, at most :data:`MAX_UP` levels up; without one, the folder
   above the nearest ``package.xml``), and then the whole tree below that root;
2. ``ROS_PACKAGE_PATH`` (each folder and the tree below it, as ROS 1 searches);
3. ``AMENT_PREFIX_PATH`` (``PREFIX/share/PKG``) and ``COLCON_PREFIX_PATH``
   (``PREFIX/share/PKG`` of a merged install, ``PREFIX/PKG/share/PKG`` of an isolated one).

Tree walks skip hidden folders and those marked ``COLCON_IGNORE``, ``CATKIN_IGNORE`` or
``AMENT_IGNORE``, go at most :data:`MAX_DEPTH` folders deep and visit at most
:data:`MAX_FOLDERS` folders each, so a description in a home folder cannot start a walk of
the whole disk.
"""

from __future__ import annotations

import os
import xml.parsers.expat
from collections.abc import Iterator, Mapping
from pathlib import Path

from robopose.config.files import read_text
from robopose.errors import ConfigError

MAX_UP = 8  # folders walked up from a description to find its repository's root
MAX_DEPTH = 8  # folders below a root that a search descends
MAX_FOLDERS = 20_000  # folders one search visits at most
MAX_PACKAGE_XML = 256 * 1024  # [bytes] a package.xml is a few kB
_IGNORE = ("COLCON_IGNORE", "CATKIN_IGNORE", "AMENT_IGNORE")


def package_name(package_xml: Path) -> str | None:
    """The ``<name>`` of a ``package.xml`` (None when it cannot be read or has none).

    A manifest that cannot be read is skipped rather than fatal: a repository may hold
    broken or template manifests that have nothing to do with the package asked for."""
    try:
        text = read_text(package_xml, MAX_PACKAGE_XML)
    except ConfigError:
        return None
    parser = xml.parsers.expat.ParserCreate()
    parser.SetParamEntityParsing(xml.parsers.expat.XML_PARAM_ENTITY_PARSING_NEVER)
    path: list[str] = []
    found: list[str] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        path.append(tag)
        if path == ["package", "name"]:
            found.append("")

    def end(tag: str) -> None:
        path.pop()

    def text_of(data: str) -> None:
        if path == ["package", "name"] and len(found) == 1:
            found[0] += data

    def refuse(*_args: object) -> None:
        raise ValueError("document type declarations are not read")

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text_of
    parser.StartDoctypeDeclHandler = refuse
    try:
        parser.Parse(text, True)
    except (xml.parsers.expat.ExpatError, ValueError):
        return None
    name = found[0].strip() if found else ""
    return name or None


def _folders(root: Path) -> Iterator[Path]:
    """``root`` and the folders below it, breadth first, within the bounds above."""
    pending = [(root, 0)]
    visited = 0
    while pending and visited < MAX_FOLDERS:
        folder, depth = pending.pop(0)
        visited += 1
        yield folder
        if depth >= MAX_DEPTH:
            continue
        try:
            entries = sorted(os.scandir(folder), key=lambda e: e.name)
        except OSError:
            continue
        names = {e.name for e in entries}
        if any(mark in names for mark in _IGNORE):
            continue
        for entry in entries:
            if entry.name.startswith(".") or entry.name == "__pycache__":
                continue
            try:
                if entry.is_dir(follow_symlinks=False):
                    pending.append((Path(entry.path), depth + 1))
            except OSError:
                continue


def repository_root(start: Path) -> Path:
    """The root of the repository holding the folder ``start`` (see the module's doc)."""
    start = start.resolve()
    chain = [start, *start.parents][: MAX_UP + 1]
    for folder in chain:
        if (folder / ".git").exists():
            return folder
    for folder in chain:
        if (folder / "package.xml").is_file():
            return folder.parent
    return start


class PackageIndex:
    """Finds packages by name for one description (results cached per name)."""

    def __init__(self, start: Path, env: Mapping[str, str] | None = None) -> None:
        self.start = start
        self.env = os.environ if env is None else env
        self._cache: dict[str, Path | None] = {}
        self._repo: dict[str, Path] | None = None
        self._ros_path: dict[str, Path] | None = None

    def _scan(self, roots: list[Path]) -> dict[str, Path]:
        found: dict[str, Path] = {}
        for root in roots:
            for folder in _folders(root):
                manifest = folder / "package.xml"
                if manifest.is_file():
                    name = package_name(manifest)
                    if name is not None:
                        found.setdefault(name, folder)
        return found

    def _env_paths(self, variable: str) -> list[Path]:
        return [Path(p) for p in self.env.get(variable, "").split(os.pathsep) if p]

    def _prefixed(self, name: str) -> Path | None:
        candidates = [p / "share" / name for p in self._env_paths("AMENT_PREFIX_PATH")]
        for prefix in self._env_paths("COLCON_PREFIX_PATH"):
            candidates += [prefix / "share" / name, prefix / name / "share" / name]
        return next((c for c in candidates if (c / "package.xml").is_file() or c.is_dir()), None)

    def find(self, name: str) -> Path | None:
        """The folder of package ``name``, or None when it is nowhere it is looked for."""
        if name in self._cache:
            return self._cache[name]
        if self._repo is None:
            self._repo = self._scan([repository_root(self.start)])
        path = self._repo.get(name)
        if path is None:
            if self._ros_path is None:
                self._ros_path = self._scan(self._env_paths("ROS_PACKAGE_PATH"))
            path = self._ros_path.get(name) or self._prefixed(name)
        self._cache[name] = path
        return path

    def searched(self) -> str:
        """Where :meth:`find` looks, in words, for an error message."""
        places = [f"the repository at {repository_root(self.start)}"]
        places += [v for v in ("ROS_PACKAGE_PATH", "AMENT_PREFIX_PATH", "COLCON_PREFIX_PATH")
                   if self.env.get(v)]
        return ", ".join(places)
