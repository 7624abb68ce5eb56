"""Expanding a ``.xacro`` description into URDF with the ``xacro`` package, without ROS.

The ``xacro`` package (an optional extra: ``pip install 'robopose[xacro]'``) does the macro
work; robopose hooks three of its module-level functions for the length of one expansion:

- ``$(find PKG)`` (and ``find()`` in ``$(eval)``) asks a :class:`PackageIndex`, so packages
  are found by their ``package.xml`` in the description's repository and the ROS path
  variables, with no ament index installed. An unknown package resolves to a placeholder
  path; an ``<xacro:include>`` of a file under it becomes an empty document with one warning
  naming the package (gazebo and ros2_control includes feed no kinematics). Whatever needed
  it fails later, and that error says which packages were left out.
- Every file xacro reads goes through :func:`robopose.config.files.read_text` (regular
  files, size capped) and a DOM builder that refuses ``<!DOCTYPE>`` and marks each element
  with the file and line it came from, so errors in the expanded URDF point at the xacro
  source (a macro's elements at the line in the macro's body).
- xacro's warnings are collected instead of printed.

xacro keeps its state in module globals, so expansions are serialised by a lock. xacro's
``${...}`` evaluates Python expressions: a xacro file is code, to be trusted like code.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import threading
import xml.dom.minidom
from collections.abc import Iterator, Mapping
from contextvars import ContextVar
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any
from xml.dom.expatbuilder import ExpatBuilderNS

from robopose.config.files import read_text
from robopose.config.packages import PackageIndex
from robopose.config.urdf_xml import Element
from robopose.errors import ConfigError

log = logging.getLogger(__name__)

XACRO_SUFFIX = ".xacro"
INSTALL_HINT = "pip install 'robopose[xacro]'"
SOURCE_ATTR = "robopose-source"  # "file-index:line", removed again after expansion
MISSING_ROOT = "/robopose-package-not-found"  # what $(find PKG) gives for an unknown PKG
MAX_MESSAGE = 300  # [characters] of a xacro error message kept (they can quote whole macros)

_LOCK = threading.Lock()
_COMMAND_LINE_ARGS: ContextVar[tuple[tuple[str, str], ...]] = ContextVar(
    "robopose_xacro_args", default=())


def is_xacro(path: str | Path) -> bool:
    """Whether ``path`` names a xacro file (``.xacro``, so also ``.urdf.xacro``)."""
    return Path(path).suffix.lower() == XACRO_SUFFIX


@contextlib.contextmanager
def command_line_arguments(pairs: tuple[tuple[str, str], ...]) -> Iterator[None]:
    """Within the block, every xacro expansion gets ``pairs`` as arguments (over those a
    YAML config gives), so one command-line option reaches every arm a command loads."""
    token = _COMMAND_LINE_ARGS.set(tuple(pairs))
    try:
        yield
    finally:
        _COMMAND_LINE_ARGS.reset(token)


@dataclass
class Expansion:
    """A xacro file expanded: URDF text, the files it read (indexes of SOURCE_ATTR), the
    packages that were not found, and xacro's warnings."""

    text: str
    files: list[str]
    missing: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def note(self) -> str:
        """What to add to an error that may come from a package left out ('' when none)."""
        if not self.missing:
            return ""
        names = ", ".join(repr(m) for m in self.missing)
        several = len(self.missing) > 1
        return (f" (package{'s' if several else ''} {names} not found: "
                f"{'their' if several else 'its'} includes were left out; the kinematics may "
                "need them)")

    def locate(self, robot: Element) -> None:
        """Give every element of the expanded ``robot`` its source file and line."""
        pending = [robot]
        while pending:
            element = pending.pop()
            source = element.attrs.pop(SOURCE_ATTR, None)
            if source is not None:
                index, _, line = source.partition(":")
                element.file, element.line = self.files[int(index)], int(line)
            pending.extend(element.children)


class _Builder(ExpatBuilderNS):
    """minidom's namespace-aware builder, refusing DOCTYPEs and marking source lines."""

    def __init__(self, index: int) -> None:
        super().__init__()
        self.index = index

    def install(self, parser: Any) -> None:
        super().install(parser)

        def refuse(*_args: object) -> None:
            raise ConfigError("XML: document type declarations (<!DOCTYPE ...>) are not "
                              "accepted", line=parser.CurrentLineNumber)

        parser.StartDoctypeDeclHandler = refuse
        parser.EntityDeclHandler = refuse

    def start_element_handler(self, name: str, attributes: Any) -> None:
        super().start_element_handler(name, attributes)
        node = self.curNode
        # xacro's own tags check their attributes (a macro call takes them as parameters).
        if isinstance(node, xml.dom.minidom.Element) and not node.tagName.startswith("xacro:"):
            line = self.getParser().CurrentLineNumber
            node.setAttribute(SOURCE_ATTR, f"{self.index}:{line}")


def _import_xacro() -> tuple[ModuleType, ModuleType]:
    try:
        import xacro
        from xacro import substitution_args
    except ImportError:
        raise ConfigError(f"reading a .xacro file needs the xacro package: {INSTALL_HINT}"
                          ) from None
    return xacro, substitution_args


class _Run:
    """One expansion's hooks into the xacro module."""

    def __init__(self, xacro: ModuleType, packages: PackageIndex) -> None:
        self.xacro, self.packages = xacro, packages
        self.expansion = Expansion("", [])
        self.original_parse = xacro.parse

    def find(self, package: str) -> str:
        path = self.packages.find(package)
        if path is not None:
            return str(path)
        if package not in self.expansion.missing:
            self.expansion.missing.append(package)
        return f"{MISSING_ROOT}/{package}"

    def warning(self, *args: object, **_kwargs: object) -> None:
        self.expansion.warnings.append(" ".join(str(a) for a in args))

    def parse(self, inp: Any, filename: str | None = None) -> Any:
        if inp is not None or filename is None:
            return self.original_parse(inp, filename)
        if filename.startswith(MISSING_ROOT + "/"):
            package = filename[len(MISSING_ROOT) + 1:].split("/", 1)[0]
            self.expansion.warnings.append(
                f"{self.xacro.filestack[-2] if len(self.xacro.filestack) > 1 else filename}: "
                f"package {package!r} not found ({self.packages.searched()}): its include "
                f"{filename[len(MISSING_ROOT) + 1:]!r} is left out")
            return xml.dom.minidom.parseString(
                '<robot xmlns:xacro="http://www.ros.org/wiki/xacro"/>')
        if not os.path.exists(filename):
            self.xacro.filestack.pop()  # as xacro's own parse: the error is the includer's
            error = FileNotFoundError(2, "No such file or directory", filename)
            raise self.xacro.XacroException(f"No such file or directory: {filename}",
                                             exc=error)
        text = read_text(filename)
        self.expansion.files.append(filename)
        try:
            return _Builder(len(self.expansion.files) - 1).parseString(text)
        except ConfigError as exc:
            raise ConfigError(exc.detail, file=filename, line=exc.line) from None


def _line_of(file: str, message: str) -> int | None:
    """The first line of ``file`` that holds what ``message`` complains about, if any."""
    snippets = []
    macro = re.search(r"unknown macro name: (\S+)", message)
    if macro:
        snippets.append("<" + macro.group(1))
    arg = re.search(r"Undefined substitution argument (\w+)", message)
    if arg:
        snippets.append(f"$(arg {arg.group(1)})")
    snippets += re.findall(r"'([^'\n]{2,})'", message) + re.findall(r'"([^"\n]{2,})"', message)
    if not snippets:
        return None
    try:
        lines = read_text(file).splitlines()
    except ConfigError:
        return None
    for snippet in snippets:
        for number, text in enumerate(lines, 1):
            if snippet in text:
                return number
    return None


def expand(path: Path, args: Mapping[str, str] | None = None,
           env: Mapping[str, str] | None = None) -> Expansion:
    """``path`` expanded with ``args`` (the command line's, :func:`command_line_arguments`,
    win over these); ``env`` stands for ``os.environ`` in the package search."""
    xacro, substitution_args = _import_xacro()
    if not path.is_file():
        read_text(path)  # the reader's own refusal: missing, a directory, a FIFO ...
    mappings = {**(args or {}), **dict(_COMMAND_LINE_ARGS.get())}
    run = _Run(xacro, PackageIndex(path.parent, env))
    hooks = ((substitution_args, "_eval_find", run.find), (xacro, "parse", run.parse),
             (xacro, "warning", run.warning))
    with _LOCK:
        saved = [(module, name, getattr(module, name)) for module, name, _ in hooks]
        saved_eval_find = substitution_args._eval_dict.get("find")
        for module, name, hook in hooks:
            setattr(module, name, hook)
        substitution_args._eval_dict["find"] = run.find
        try:
            document = xacro.process_file(str(path), mappings=mappings, verbosity=0)
            run.expansion.text = document.toxml()
        except xacro.XacroException as exc:
            raise _located(xacro, exc, run.expansion, str(path)) from None
        except xml.parsers.expat.ExpatError as exc:
            file = xacro.filestack[-1] if xacro.filestack else str(path)
            raise ConfigError(f"XML: {xml.parsers.expat.ErrorString(exc.code)}",
                              file=file, line=exc.lineno) from None
        finally:
            for module, name, original in saved:
                setattr(module, name, original)
            substitution_args._eval_dict["find"] = saved_eval_find
            xacro.substitution_args_context["arg"] = {}
    for warning in run.expansion.warnings:
        log.warning("%s", warning)
    return run.expansion


def _located(xacro: ModuleType, exc: Exception, expansion: Expansion, top: str) -> ConfigError:
    """A xacro error as a ConfigError at the file (and, where it can be found, the line)."""
    file = next((f for f in reversed(xacro.filestack or []) if f), top)
    macros = [m for m in getattr(exc, "macros", []) if getattr(m, "history", None)]
    message = " ".join(str(exc).split())
    if isinstance(getattr(exc, "exc", None), xacro.substitution_args.ArgException):
        name = str(exc.exc)  # type: ignore[attr-defined]  # XacroException keeps the cause
        message = (f"undefined xacro argument {name!r}: give it as --xacro-arg {name}:=VALUE "
                   f"or under xacro_args: in the config")
        line = _line_of(file, f"Undefined substitution argument {name}")
    else:
        line = _line_of(file, message)
    if macros:
        message += f" (in macro {macros[-1].body.getAttribute('name')!r})"
    if MISSING_ROOT in message:
        message = message.replace(MISSING_ROOT + "/", "<package not found>/")
    if len(message) > MAX_MESSAGE:
        message = message[:MAX_MESSAGE] + " ..."
    return ConfigError(f"xacro: {message}{expansion.note()}", file=file, line=line)
