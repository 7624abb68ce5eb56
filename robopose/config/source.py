"""YAML documents that remember where every key came from, for located error messages.

``Document.load(path)`` parses with PyYAML's safe loader (bounded, see
:mod:`robopose.config.bounded_yaml`) and records the line of every
mapping key and sequence item. ``Node`` walks the parsed data and raises
:class:`~robopose.errors.ConfigError` naming ``file:line: key.path`` on any bad value, so the
validation code of each file format reads like a schema.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import yaml

from robopose.config.bounded_yaml import BoundedLoader, located_yaml_error
from robopose.config.files import read_text
from robopose.config.limits import MAX_FILE_BYTES, MAX_VALUE
from robopose.errors import ConfigError

KeyPath = tuple[Any, ...]
_MAX_MESSAGE = 600  # [characters] of one error message
_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")  # what a collection may be


def format_path(path: KeyPath) -> str:
    """``("joints", 2, "axis")`` → ``"joints[2].axis"``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


class Document:
    """A parsed YAML file: its data, plus the 1-based line of every key path.

    Parsing goes through :class:`~robopose.config.bounded_yaml.BoundedLoader`, so aliases,
    nesting and size are bounded, and files are read by :func:`~robopose.config.files.read_text`
    (regular files only, size capped).
    """

    def __init__(self, text: str, file: str = "<string>") -> None:
        self.file = file
        self.lines: dict[KeyPath, int] = {}
        if len(text) > MAX_FILE_BYTES:
            raise ConfigError(f"text too large: {len(text):,} characters; at most "
                              f"{MAX_FILE_BYTES:,}", file=file)
        loader = None
        try:
            loader = BoundedLoader(text, file)  # PyYAML's own reader checks the text here
            node = loader.get_single_node()
            self.data = None if node is None else self._build(loader, node, ())
            self.lines.setdefault((), 1)  # an empty file is wrong at its first line
        except yaml.YAMLError as exc:
            raise located_yaml_error(exc, text, file) from None
        except RecursionError:  # the depth cap keeps every walk far from the stack's limit
            raise ConfigError("YAML: nested too deeply", file=file) from None
        finally:
            if loader is not None:
                loader.dispose()

    @classmethod
    def load(cls, path: str | Path) -> Document:
        """Read and parse ``path``; an unreadable or unsuitable file is a ConfigError too."""
        return cls(read_text(path), str(path))

    def _scalar(self, loader: BoundedLoader, node: yaml.Node) -> Any:
        try:
            return loader.construct_object(node, deep=True)
        except (ValueError, OverflowError) as exc:  # e.g. a 5,000-digit int, a 13th month
            value = str(node.value)
            shown = repr(value) if len(value) <= 30 else \
                f"{value[:20]!r}... ({len(value):,} characters)"
            reason = str(exc).split(":")[0]
            raise ConfigError(f"YAML: cannot read {shown}: {reason}", file=self.file,
                              line=node.start_mark.line + 1) from None

    def _build(self, loader: BoundedLoader, node: yaml.Node, path: KeyPath) -> Any:
        self.lines.setdefault(path, node.start_mark.line + 1)
        if not isinstance(node, yaml.ScalarNode) and node.tag not in _PLAIN_TAGS:
            raise ConfigError(f"YAML: the tag {node.tag!r} is not accepted here",
                              file=self.file, line=node.start_mark.line + 1,
                              key=format_path(path) or None)
        if isinstance(node, yaml.MappingNode):
            loader.flatten_mapping(node)
            out: dict[Any, Any] = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise ConfigError(
                        "mapping keys must be plain scalars",
                        file=self.file, line=key_node.start_mark.line + 1, key=format_path(path),
                    )
                key = self._scalar(loader, key_node)
                if not isinstance(key, (str, int, float, bool)) and key is not None:
                    raise ConfigError(
                        "mapping keys must be plain scalars",
                        file=self.file, line=key_node.start_mark.line + 1, key=format_path(path),
                    )
                if key in out:
                    raise ConfigError(
                        f"duplicate key {key!r}",
                        file=self.file,
                        line=key_node.start_mark.line + 1,
                        key=format_path(path),
                    )
                child = (*path, key)
                self.lines[child] = key_node.start_mark.line + 1
                out[key] = self._build(loader, value_node, child)
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self._build(loader, item, (*path, i)) for i, item in enumerate(node.value)]
        return self._scalar(loader, node)

    def line(self, path: KeyPath) -> int | None:
        """The line of ``path``, or of its nearest recorded ancestor."""
        while path not in self.lines and path:
            path = path[:-1]
        return self.lines.get(path)

    @property
    def root(self) -> Node:
        return Node(self, (), self.data)


_TYPE_NAMES = {
    dict: "a mapping",
    list: "a list",
    str: "a string",
    int: "an integer",
    float: "a number",
    bool: "true or false",
}


def _describe(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (dict, list)):
        return _TYPE_NAMES[type(value)]
    return _short(value)


def _short(value: Any) -> str:
    """``repr(value)``, cut short for a huge integer."""
    if isinstance(value, int) and value.bit_length() > 100:
        return f"an integer of {value.bit_length()} bits"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


class Node:
    """A value inside a :class:`Document`, with the means to complain about it precisely."""

    __slots__ = ("doc", "path", "value")

    def __init__(self, doc: Document, path: KeyPath, value: Any) -> None:
        self.doc = doc
        self.path = path
        self.value = value

    # -- errors --------------------------------------------------------------------------

    @property
    def line(self) -> int | None:
        return self.doc.line(self.path)

    @property
    def key(self) -> str:
        return format_path(self.path)

    def error(self, message: str) -> ConfigError:
        """A :class:`ConfigError` located at this node (raise it); a message swollen by a
        huge value from the file is cut short."""
        if len(message) > _MAX_MESSAGE:
            message = f"{message[:_MAX_MESSAGE - 40]} ... ({len(message):,} characters)"
        key = self.key
        if len(key) > _MAX_MESSAGE // 4:
            key = f"{key[:_MAX_MESSAGE // 4]}..."
        return ConfigError(message, file=self.doc.file, line=self.line, key=key or None)

    # -- structure -----------------------------------------------------------------------

    def is_missing(self) -> bool:
        return self.value is None

    def mapping(self, required: tuple[str, ...] = (), optional: tuple[str, ...] = ()) -> Node:
        """Check this is a mapping with the ``required`` keys and no keys outside both lists."""
        if not isinstance(self.value, dict):
            raise self.error(f"expected a mapping, got {_describe(self.value)}")
        allowed = (*required, *optional)
        for key in self.value:
            if key not in allowed:
                raise self.child(key).error(
                    f"unknown key {key!r}; allowed: {', '.join(allowed)}"
                )
        for key in required:
            if key not in self.value:
                raise self.error(f"missing key {key!r}")
        return self

    def child(self, key: Any) -> Node:
        value = self.value.get(key) if isinstance(self.value, dict) else None
        if isinstance(self.value, list) and isinstance(key, int) and 0 <= key < len(self.value):
            value = self.value[key]
        return Node(self.doc, (*self.path, key), value)

    __getitem__ = child

    def get(self, key: str) -> Node | None:
        """The child ``key``, or ``None`` where it is absent or null."""
        if isinstance(self.value, dict) and self.value.get(key) is not None:
            return Node(self.doc, (*self.path, key), self.value[key])
        return None

    def has(self, key: str) -> bool:
        return isinstance(self.value, dict) and key in self.value

    def items(self) -> Iterator[tuple[str, Node]]:
        """(key, child) pairs of a mapping; keys must be strings."""
        if not isinstance(self.value, dict):
            raise self.error(f"expected a mapping, got {_describe(self.value)}")
        for key in self.value:
            if not isinstance(key, str):
                raise self.child(key).error(f"keys here must be names, got {key!r}")
            yield key, self.child(key)

    def list(self, min_length: int = 0) -> list[Node]:
        """The items of a sequence."""
        if not isinstance(self.value, list):
            raise self.error(f"expected a list, got {_describe(self.value)}")
        if len(self.value) < min_length:
            raise self.error(f"expected at least {min_length} items, got {len(self.value)}")
        return [self.child(i) for i in range(len(self.value))]

    # -- scalars -------------------------------------------------------------------------

    def as_str(self, choices: tuple[str, ...] | None = None) -> str:
        if not isinstance(self.value, str) or not self.value:
            raise self.error(f"expected a string, got {_describe(self.value)}")
        if choices is not None and self.value not in choices:
            raise self.error(f"expected one of {', '.join(choices)}, got {self.value!r}")
        return self.value

    def as_float(self, *, minimum: float | None = None, maximum: float | None = None,
                 positive: bool = False, allow_inf: bool = False,
                 bound: float = MAX_VALUE) -> float:
        """A number within ±``bound`` (and ``minimum``/``maximum``, ``positive``); NaN never,
        ±inf only with ``allow_inf`` (a continuous joint's limits)."""
        value = self.value
        if isinstance(value, str) and allow_inf and value.strip().lower() in {"inf", "+inf", "-inf"}:
            value = float(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(f"expected a number, got {_describe(self.value)}")
        try:
            value = float(value)
        except OverflowError:  # an integer beyond any float
            raise self.error(f"expected a number within ±{bound:g}, got {_short(self.value)}"
                             ) from None
        if math.isnan(value) or (math.isinf(value) and not allow_inf):
            raise self.error(f"expected a finite number, got {_short(self.value)}")
        if positive and not value > 0:
            raise self.error(f"expected a positive number, got {_short(self.value)}")
        if minimum is not None and value < minimum:
            raise self.error(f"expected a number ≥ {minimum:g}, got {_short(self.value)}")
        if maximum is not None and value > maximum:
            raise self.error(f"expected a number ≤ {maximum:g}, got {_short(self.value)}")
        if math.isfinite(value) and abs(value) > bound:
            raise self.error(f"{value:g} is beyond any sane value; expected a number within "
                             f"±{bound:g}")
        return value

    def as_int(self, *, minimum: int | None = None, maximum: int | None = None,
               choices: tuple[int, ...] | None = None) -> int:
        if isinstance(self.value, bool) or not isinstance(self.value, int):
            raise self.error(f"expected an integer, got {_describe(self.value)}")
        if choices is not None and self.value not in choices:
            raise self.error(
                f"expected one of {', '.join(map(str, choices))}, got {_short(self.value)}"
            )
        if (minimum is not None and self.value < minimum) or (
            maximum is not None and self.value > maximum
        ):
            wanted = (f"in {minimum}..{maximum}" if minimum is not None and maximum is not None
                      else f"≥ {minimum}" if minimum is not None else f"≤ {maximum}")
            raise self.error(f"expected an integer {wanted}, got {_short(self.value)}")
        return self.value

    def as_bool(self) -> bool:
        if not isinstance(self.value, bool):
            raise self.error(f"expected true or false, got {_describe(self.value)}")
        return self.value

    def as_floats(self, length: int, *, allow_inf: bool = False,
                  bound: float = MAX_VALUE) -> tuple[float, ...]:
        """A list of exactly ``length`` numbers (``joints[2].axis: expected 3 numbers, got 2``),
        each within ±``bound``."""
        if not isinstance(self.value, list) or len(self.value) != length:
            got = len(self.value) if isinstance(self.value, list) else _describe(self.value)
            raise self.error(f"expected {length} numbers, got {got}")
        return tuple(item.as_float(allow_inf=allow_inf, bound=bound) for item in self.list())
