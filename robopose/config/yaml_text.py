"""A YAML file's text with the node tree it parses to, and edits of that text in place.

Saving into a file the user wrote must keep what they wrote: comments, key order, flow or
block style, quoting, and every number as it was typed (``0.30``, ``-3.14159``). So nothing
is re-dumped: the text is parsed by the bounded loader
(:class:`~robopose.config.bounded_yaml.BoundedLoader`, same limits and located errors as
every load) into nodes that carry their character offsets, and a change is a replacement of
one span of the original text. Whatever no edit touches stays byte for byte.

:class:`YamlText` answers where things are (a node's span, the lines of a mapping entry or
a list item, the column its siblings start at) and renders new values the way PyYAML's safe
dumper would (floats in their shortest form that reads back exactly).
:class:`TextEdits` collects the replacements and applies them at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import yaml

from robopose.config.bounded_yaml import BoundedLoader, located_yaml_error
from robopose.config.limits import MAX_FILE_BYTES
from robopose.errors import ConfigError

_WIDE = 1 << 30  # line width for rendered values: never folded


class _Dumper(yaml.SafeDumper):
    """Block lists indented under their key; lists of plain values, and mappings of plain
    values and such lists, in flow style; infinities as ``.inf``."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _depth(data: Any) -> int:
    """How deep collections nest in ``data`` (0 for a plain value)."""
    if isinstance(data, (dict, list)):
        values = data.values() if isinstance(data, dict) else data
        return 1 + max((_depth(v) for v in values), default=0)
    return 0


def _represent_list(dumper: yaml.SafeDumper, data: list) -> yaml.Node:
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=_depth(data) == 1)


def _represent_dict(dumper: yaml.SafeDumper, data: dict) -> yaml.Node:
    # a joint, a servo, a pose, a shape: one line, as the bundled configs write them
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(),
                                    flow_style=bool(data) and _depth(data) <= 2)


def _represent_float(dumper: yaml.SafeDumper, data: float) -> yaml.Node:
    if math.isinf(data):
        return dumper.represent_scalar("tag:yaml.org,2002:float", ".inf" if data > 0 else "-.inf")
    return dumper.represent_float(data)


class Block(dict):
    """A mapping :func:`block_text` writes in block style whatever its depth (an entry added
    beside block-style siblings)."""


def _represent_block(dumper: yaml.SafeDumper, data: Block) -> yaml.Node:
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=False)


_Dumper.add_representer(list, _represent_list)
_Dumper.add_representer(dict, _represent_dict)
_Dumper.add_representer(Block, _represent_block)
_Dumper.add_representer(float, _represent_float)


class _FlowDumper(yaml.SafeDumper):
    """Everything in flow style; infinities as ``.inf``."""


_FlowDumper.add_representer(float, _represent_float)


def flow_text(value: Any, style: str | None = None) -> str:
    """``value`` as one line of flow YAML, safe inside a flow collection (``style``: quote
    strings with ``'`` or ``"``)."""
    text = yaml.dump([value], Dumper=_FlowDumper, default_flow_style=True, width=_WIDE,
                     allow_unicode=True, default_style=style, sort_keys=False)
    text = text.strip()
    if text.startswith("!!"):  # default_style tags the list itself; never for our values
        raise ValueError(f"cannot render {value!r} as flow YAML")
    return text[1:-1]


def block_text(value: Any) -> str:
    """``value`` (a mapping or list) in block style at column 0, one ``\\n`` per line; lists
    of plain values, and mappings of plain values and such lists, stay on one line."""
    return yaml.dump(value, Dumper=_Dumper, default_flow_style=False, width=_WIDE,
                     allow_unicode=True, sort_keys=False)


def scalar_text(value: Any, old: yaml.ScalarNode | None = None) -> str:
    """A plain value as YAML text; a string keeps ``old``'s quote style when it had one."""
    style = old.style if old is not None and old.style in ("'", '"') else None
    if isinstance(value, str) and style is not None:
        return flow_text(value, style)
    return flow_text(value)


@dataclass
class TextEdits:
    """Replacements of spans of one text; spans never overlap (an insertion may sit at the
    start or end of a replaced span)."""

    edits: list[tuple[int, int, str]] = field(default_factory=list)

    def replace(self, start: int, end: int, text: str) -> None:
        self.edits.append((start, end, text))

    def insert(self, at: int, text: str) -> None:
        self.edits.append((at, at, text))

    def __bool__(self) -> bool:
        return bool(self.edits)

    def apply(self, text: str) -> str:
        # From the end backwards, so earlier offsets stay valid; at one offset the replaced
        # span goes first, and insertions land before what follows it, in the order made.
        order = sorted(range(len(self.edits)),
                       key=lambda i: (self.edits[i][0], self.edits[i][1] > self.edits[i][0], i),
                       reverse=True)
        out = text
        last = len(text) + 1
        for i in order:
            start, end, new = self.edits[i]
            if end > last:
                raise ValueError(f"overlapping edits at {start}..{end}")
            out = out[:start] + new + out[end:]
            last = start
        return out


class YamlText:
    """One YAML document's text, its composed nodes (with character offsets) and values."""

    def __init__(self, text: str, file: str = "<string>") -> None:
        if len(text) > MAX_FILE_BYTES:
            raise ConfigError(f"text too large: {len(text):,} characters; at most "
                              f"{MAX_FILE_BYTES:,}", file=file)
        self.text = text
        self.file = file
        self._loader = BoundedLoader(text, file)
        try:
            self.root: yaml.Node | None = self._loader.get_single_node()
        except yaml.YAMLError as exc:
            raise located_yaml_error(exc, text, file) from None
        except RecursionError:
            raise ConfigError("YAML: nested too deeply", file=file) from None

    def value(self, node: yaml.Node) -> Any:
        """The plain data ``node`` stands for (what the safe loader builds)."""
        try:
            return self._loader.construct_object(node, deep=True)
        except (yaml.YAMLError, ValueError, OverflowError) as exc:
            raise ConfigError(f"YAML: cannot read {node.value!r}: {exc}", file=self.file,
                              line=node.start_mark.line + 1) from None

    @property
    def data(self) -> Any:
        return None if self.root is None else self.value(self.root)

    # -- geometry ----------------------------------------------------------------------------

    def line_start(self, at: int) -> int:
        return self.text.rfind("\n", 0, at) + 1

    def line_end(self, at: int) -> int:
        """The offset just past the line break of the line holding ``at`` (or the text's end)."""
        found = self.text.find("\n", at)
        return len(self.text) if found < 0 else found + 1

    def content_end(self, node: yaml.Node) -> int:
        """Where ``node``'s own text ends: a block collection ends with its last value (its
        end mark sits at the next token, past any comment lines that follow)."""
        while isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and not node.flow_style \
                and node.value:
            last = node.value[-1]
            node = last[1] if isinstance(node, yaml.MappingNode) else last
        return node.end_mark.index

    def entry_end(self, node: yaml.Node) -> int:
        """The end of the line ``node``'s text ends on, line break included (a trailing
        comment on that line goes with it)."""
        end = self.content_end(node)
        if end > 0 and self.text[end - 1] == "\n":  # a block scalar keeps its line break
            return end
        return self.line_end(end)

    def starts_line(self, at: int) -> bool:
        """Only blanks stand between the line's start and ``at``."""
        return not self.text[self.line_start(at):at].strip()

    def column(self, at: int) -> int:
        return at - self.line_start(at)

    def dash_column(self, item: yaml.Node) -> int:
        """The column of the ``-`` that introduces a block list item."""
        dash = self.text.rfind("-", self.line_start(item.start_mark.index),
                               item.start_mark.index)
        return self.column(dash) if dash >= 0 else self.column(item.start_mark.index)

    def colon_after(self, key: yaml.Node) -> int:
        """The offset just past the ``:`` that follows the mapping key ``key``."""
        return self.text.index(":", key.end_mark.index) + 1
