"""Merge new plain data into a YAML file's text as the smallest edit of that text.

``merge_text(doc, new)`` walks the file's nodes beside ``new`` (the data the file should
hold from now on) and edits only what differs:

- a value equal to what the file holds (``0.30`` and ``0.3``, ``2`` and ``2.0`` are equal)
  is left as written, number text, quoting and all;
- a changed scalar has its text replaced (a string keeps its quote style);
- a mapping keeps its keys in the file's order; a removed key's line goes (in a flow mapping
  its ``key: value,``), an added key is written after the key it follows in ``new``, in the
  style of its siblings (flow entries stay flow, block entries block, at their column);
  a key in ``renames`` is renamed in place, its value merged;
- a list is matched item by item (items with a ``name`` by name, others by value), so an
  inserted, removed or changed item edits that item alone.

Comment lines are never removed, except those inside a flow collection that is replaced
whole. Edits the text cannot carry (a value reached through a YAML alias, a ``<<`` merge key)
raise :class:`CannotMerge`; the caller decides what to do instead.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping
from typing import Any

import yaml

from robopose.config.yaml_text import Block, TextEdits, YamlText, block_text, flow_text, scalar_text

_COMMENT_AFTER = re.compile(r"([ \t]+)#")


class CannotMerge(Exception):
    """The change cannot be made as an edit of the existing text (the reason is the message)."""


def same(a: Any, b: Any) -> bool:
    """Equal as data: numbers by value (``2 == 2.0``), booleans only to booleans, mappings
    whatever their key order."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b


def _canon(value: Any) -> str:
    """A text equal for values that are :func:`same`."""
    if isinstance(value, bool) or value is None:
        return repr(value)
    if isinstance(value, (int, float)):
        return repr(float(value))
    if isinstance(value, dict):
        return "{" + ",".join(sorted(f"{_canon(k)}:{_canon(v)}" for k, v in value.items())) + "}"
    if isinstance(value, list):
        return "[" + ",".join(_canon(v) for v in value) + "]"
    return repr(value)


def ident(value: Any, renames: Mapping[str, str]) -> str:
    """What a list item is matched by: its ``name`` (through ``renames``), else its value."""
    if isinstance(value, dict) and isinstance(value.get("name"), str):
        name: str = value["name"]
        return "name:" + renames.get(name, name)
    return "value:" + _canon(value)


class _Merger:
    def __init__(self, doc: YamlText, renames: Mapping[str, str]) -> None:
        self.doc = doc
        self.renames = dict(renames)
        self.edits = TextEdits()
        self.shared = _shared_nodes(doc.root)

    # -- dispatch ------------------------------------------------------------------------------

    def merge(self, node: yaml.Node, new: Any, colon: int | None = None) -> None:
        if same(self.doc.value(node), new):
            return
        if id(node) in self.shared:
            raise CannotMerge(f"line {node.start_mark.line + 1}: the value is shared through a "
                              f"YAML alias")
        if isinstance(node, yaml.MappingNode) and isinstance(new, dict) and node.value:
            self._mapping(node, new, colon)
        elif isinstance(node, yaml.SequenceNode) and isinstance(new, list) and node.value:
            self._sequence(node, new, colon)
        else:
            self._replace(node, new)

    def _replace(self, node: yaml.Node, new: Any) -> None:
        """``node``'s whole text replaced by ``new``, rendered in flow style."""
        doc = self.doc
        start, end = node.start_mark.index, doc.content_end(node)
        if isinstance(node, yaml.ScalarNode) and not isinstance(new, (dict, list)):
            text = scalar_text(new, node)
        else:
            text = flow_text(new)
        if start == end and start > 0 and not doc.text[start - 1].isspace():
            text = " " + text  # an empty value right after its ``key:`` or ``-``
        blanks = _COMMENT_AFTER.match(doc.text, end)
        if blanks is not None and isinstance(node, yaml.ScalarNode):
            # the trailing comment keeps its column where the blanks before it allow
            width = len(blanks[1])
            text += " " * max(1, width - (len(text) - (end - start)))
            end += width
        doc_block = isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and not node.flow_style
        if doc_block and doc.starts_line(start):
            # a block collection on lines of its own: the flow text takes its place there, one
            # step further in for a list (a list may sit at its key's own column, a value not)
            column = doc.column(start) + (2 if isinstance(node, yaml.SequenceNode) else 0)
            text = " " * column + text + "\n"
            start, end = doc.line_start(start), doc.entry_end(node)
        self.edits.replace(start, end, text)

    # -- mappings ------------------------------------------------------------------------------

    def _mapping(self, node: yaml.MappingNode, new: dict, colon: int | None) -> None:
        doc = self.doc
        keys = [doc.value(k) for k, _ in node.value]
        if any(k.tag == "tag:yaml.org,2002:merge" for k, _ in node.value):
            raise CannotMerge(f"line {node.start_mark.line + 1}: a '<<' merge key")
        old = set(keys)
        target: list[Any] = []  # the new key of each old entry, or None when it goes
        for key in keys:
            renamed = self.renames.get(key) if isinstance(key, str) else None
            if key in new:
                target.append(key)
            elif renamed is not None and renamed in new and renamed not in old:
                target.append(renamed)
            else:
                target.append(None)
        kept = [i for i, t in enumerate(target) if t is not None]
        added = [k for k in new if k not in old and k not in target]
        if not kept:
            self._emptied(node, new, colon)
            return
        for i in kept:
            key_node, value_node = node.value[i]
            if target[i] != keys[i]:
                self.edits.replace(key_node.start_mark.index, key_node.end_mark.index,
                                   scalar_text(target[i], key_node))
            self.merge(value_node, new[target[i]], doc.colon_after(key_node))
        gone = [i for i, t in enumerate(target) if t is None]
        if node.flow_style:
            spans = [(k.start_mark.index, doc.content_end(v)) for k, v in node.value]
            self._flow_delete(spans, gone)
        else:
            for i in gone:
                self._block_delete_entry(node, i)
        # each added key goes after the key before it in ``new`` that the file has
        where = {t: i for i, t in enumerate(target) if t is not None}
        order = list(new)
        for key in added:
            anchor = next((where[k] for k in reversed(order[:order.index(key)]) if k in where),
                          None)
            self._insert_entry(node, key, new[key], anchor, kept)

    def _emptied(self, node: yaml.MappingNode | yaml.SequenceNode, new: Any,
                 colon: int | None) -> None:
        """Every old entry goes: a block collection's lines are dropped one by one (comment
        lines between them stay) and the new value follows the ``key:``."""
        doc = self.doc
        mapping = isinstance(node, yaml.MappingNode)
        first = node.value[0][0] if mapping else node.value[0]
        start = first.start_mark.index if mapping else \
            doc.line_start(first.start_mark.index) + doc.dash_column(first)
        if node.flow_style or colon is None or not doc.starts_line(start):
            self._replace(node, new)
            return
        for i, entry in enumerate(node.value):
            if isinstance(node, yaml.MappingNode):
                self._block_delete_entry(node, i)
            else:
                self._block_delete_item(entry)
        self.edits.insert(colon, " " + flow_text(new))

    def _block_delete_entry(self, node: yaml.MappingNode, i: int) -> None:
        doc = self.doc
        key, value = node.value[i]
        if not doc.starts_line(key.start_mark.index):  # ``- key: v``: the item's first key
            raise CannotMerge(f"line {key.start_mark.line + 1}: removing the first key of a "
                              f"list item")
        self.edits.replace(doc.line_start(key.start_mark.index), doc.entry_end(value), "")

    def _insert_entry(self, node: yaml.MappingNode, key: Any, value: Any, anchor: int | None,
                      kept: list[int]) -> None:
        doc = self.doc
        if node.flow_style:
            if anchor is None:
                at = node.value[kept[0]][0].start_mark.index
                self.edits.insert(at, f"{flow_text(key)}: {flow_text(value)}, ")
            else:
                at = doc.content_end(node.value[anchor][1])
                self.edits.insert(at, f", {flow_text(key)}: {flow_text(value)}")
            return
        first_key, sibling = node.value[kept[0]]
        if anchor is None and doc.starts_line(first_key.start_mark.index):
            at = doc.line_start(first_key.start_mark.index)
        else:
            at = doc.entry_end(node.value[kept[-1] if anchor is None else anchor][1])
        column = doc.column(first_key.start_mark.index)
        if isinstance(value, (dict, list)) and value and isinstance(
                sibling, (yaml.MappingNode, yaml.SequenceNode)) and sibling.flow_style:
            text = f"{flow_text(key)}: {flow_text(value)}\n"
        elif isinstance(value, dict) and value and isinstance(sibling, yaml.MappingNode):
            text = block_text(Block({key: Block(value)}))
        elif isinstance(value, (dict, list)) and value:
            # the entry itself is a block line ``key: ...`` (a plain one-entry mapping of
            # plain values would be dumped as ``{key: ...}``, a line that does not parse here)
            text = block_text(Block({key: value}))
        else:
            text = f"{flow_text(key)}: {flow_text(value)}\n"
        self._insert_lines(at, text, column)

    # -- lists ---------------------------------------------------------------------------------

    def _ident(self, value: Any, old: bool) -> str:
        return ident(value, self.renames if old else {})

    def _sequence(self, node: yaml.SequenceNode, new: list, colon: int | None) -> None:
        doc = self.doc
        items = node.value
        old_ids = [self._ident(doc.value(item), True) for item in items]
        new_ids = [self._ident(v, False) for v in new]
        pairs, gone, inserts = pair_items(old_ids, new_ids)
        if not pairs:
            self._emptied(node, new, colon)
            return
        kept = [i for i, _ in pairs]
        for i, j in pairs:
            self.merge(items[i], new[j])
        if node.flow_style:
            self._flow_delete([(item.start_mark.index, doc.content_end(item)) for item in items],
                              gone)
        else:
            for i in gone:
                self._block_delete_item(items[i])
        for before, j in inserts:
            anchor = max((i for i in kept if i < before), default=None)
            self._insert_item(node, new[j], anchor, kept)

    def _block_delete_item(self, item: yaml.Node) -> None:
        doc = self.doc
        dash = doc.line_start(item.start_mark.index) + doc.dash_column(item)
        if not doc.starts_line(dash):
            raise CannotMerge(f"line {item.start_mark.line + 1}: removing an item of a list "
                              f"nested on one line")
        self.edits.replace(doc.line_start(dash), doc.entry_end(item), "")

    def _insert_item(self, node: yaml.SequenceNode, value: Any, anchor: int | None,
                     kept: list[int]) -> None:
        doc = self.doc
        items = node.value
        if node.flow_style:
            if anchor is None:
                self.edits.insert(items[kept[0]].start_mark.index, flow_text(value) + ", ")
            else:
                self.edits.insert(doc.content_end(items[anchor]), ", " + flow_text(value))
            return
        sibling = items[kept[0]]
        column = doc.dash_column(sibling)
        dash = doc.line_start(sibling.start_mark.index) + column
        if anchor is None and doc.starts_line(dash):
            at = doc.line_start(dash)
        elif anchor is None:  # the first item shares its line with the list's own dash
            raise CannotMerge(f"line {sibling.start_mark.line + 1}: inserting before the first "
                              f"item of a list nested on one line")
        else:
            at = doc.entry_end(items[anchor])
        flow = isinstance(sibling, (yaml.MappingNode, yaml.SequenceNode)) and sibling.flow_style
        if flow or not isinstance(value, (dict, list)) or not value:
            text = f"- {flow_text(value)}\n"
        elif isinstance(value, dict) and isinstance(sibling, yaml.MappingNode):
            text = block_text([Block(value)])  # a key frame among block-style key frames
        else:
            text = block_text([value])
        self._insert_lines(at, text, column)

    # -- shared --------------------------------------------------------------------------------

    def _flow_delete(self, spans: list[tuple[int, int]], gone: list[int]) -> None:
        """Remove the flow entries ``gone`` (``spans``: each entry's start and end) with their
        commas: a run up to the next entry that stays, a run at the end from the one before."""
        gone_set = set(gone)
        i = 0
        while i < len(spans):
            if i not in gone_set:
                i += 1
                continue
            j = i
            while j + 1 < len(spans) and j + 1 in gone_set:
                j += 1
            if j + 1 < len(spans):
                self.edits.replace(spans[i][0], spans[j + 1][0], "")
            else:  # i > 0: some entry stays (the caller checked)
                self.edits.replace(spans[i - 1][1], spans[j][1], "")
            i = j + 1

    def _insert_lines(self, at: int, text: str, column: int) -> None:
        """Insert whole lines at the line start ``at``, each indented by ``column``."""
        pad = " " * column
        lines = "".join(pad + line if line.strip() else line for line in text.splitlines(True))
        if at == len(self.doc.text) and self.doc.text and not self.doc.text.endswith("\n"):
            lines = "\n" + lines
        self.edits.insert(at, lines)


def pair_items(old: list[str], new: list[str]) -> tuple[
        list[tuple[int, int]], list[int], list[tuple[int, int]]]:
    """Match two lists of item identities: the (old, new) index pairs to merge, the old items
    that go, and the new items to insert as (old index they go before, new index). Lists of
    one length without names are paired by position (every key frame retimed is not a
    removal and an insertion of each); otherwise by longest matching runs."""
    named = any(i.startswith("name:") for i in (*old, *new))
    if len(old) == len(new) and not named:
        return [(i, i) for i in range(len(old))], [], []
    pairs: list[tuple[int, int]] = []
    gone: list[int] = []
    inserts: list[tuple[int, int]] = []
    matcher = difflib.SequenceMatcher(None, old, new, autojunk=False)
    for op, i1, i2, j1, j2 in matcher.get_opcodes():
        n = min(i2 - i1, j2 - j1) if op == "replace" else (i2 - i1 if op == "equal" else 0)
        pairs += [(i1 + k, j1 + k) for k in range(n)]
        gone += range(i1 + n, i2)
        inserts += [(i2, j) for j in range(j1 + n, j2)]
    return pairs, gone, inserts


def _shared_nodes(root: yaml.Node | None) -> set[int]:
    """The nodes reached more than once (through aliases), with everything inside them."""
    seen: set[int] = set()
    shared: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)] if root is not None else []
    while stack:
        node, inside_shared = stack.pop()
        if id(node) in seen or inside_shared:
            shared.add(id(node))
            inside_shared = True
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            stack += [(n, inside_shared) for pair in node.value for n in pair]
        elif isinstance(node, yaml.SequenceNode):
            stack += [(n, inside_shared) for n in node.value]
    return shared


def merge_text(doc: YamlText, new: Any, renames: Mapping[str, str] | None = None) -> str:
    """``doc``'s text edited so that it holds ``new`` (see the module); ``renames`` maps old
    mapping keys and ``name:`` values to new ones, to be renamed in place."""
    if doc.root is None:
        raise CannotMerge("the file holds no YAML document")
    merger = _Merger(doc, renames or {})
    merger.merge(doc.root, new)
    return _newlines_like(doc.text, merger.edits.apply(doc.text))


def _newlines_like(original: str, text: str) -> str:
    """``text`` with the line ends the user's file uses: inserted lines are written with LF, so
    in a file whose lines end in CR LF (as Windows editors write them) they get CR LF too."""
    crlf = original.count("\r\n")
    if not crlf or crlf < original.count("\n") - crlf:
        return text
    return re.sub(r"(?<!\r)\n", "\r\n", text)
