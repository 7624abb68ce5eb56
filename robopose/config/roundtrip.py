"""Writing into a YAML file the user wrote, keeping what they wrote.

Every writer into an existing config or animation goes through here: the editor's save of an
arm and of an animation, a structure edit, a retimed or captured animation, calibration. The
new content is merged into the file's text as the smallest edit of it
(:mod:`robopose.config.yaml_merge`): comments, key order, flow or block style, quoting and
every number the change does not touch stay byte for byte.

- :func:`update_yaml_file` / :func:`set_values`: targeted edits of a file, written atomically
  (:mod:`robopose.config.config_edits` checks that an arm config still loads as one).
- :func:`write_merged`: what ``save_arm`` and ``save_animation`` use: the file's new data,
  plus the fresh text to write when there is no file yet.
- :func:`reconcile`: the new data with each part the model did not change taken from the
  file as written (so unchanged limits stay the user's limits, not the ones in force).

An existing file that does not parse as YAML is never overwritten: the save is refused with
the file's own located error. An edit the text cannot carry (a value shared through a YAML
alias, a ``<<`` merge key) writes the fresh text, after keeping the user's file as
``NAME.bak`` beside it.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from robopose.config.atomic import write_target, write_text_atomic
from robopose.config.files import read_text
from robopose.config.yaml_merge import CannotMerge, ident, merge_text, pair_items, same
from robopose.config.yaml_text import YamlText
from robopose.errors import ConfigError

KeyPath = tuple[Any, ...]


class Missing:
    """No value: the key is absent (the file leaves it to its default)."""

    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = Missing()
DELETE: Any = type("_Delete", (), {"__repr__": lambda self: "DELETE"})()
"""A value for :func:`set_values` that removes the key."""


def _key_path(path: str | KeyPath) -> KeyPath:
    return tuple(path.split(".")) if isinstance(path, str) else tuple(path)


def _index(items: list, key: Any) -> int:
    """``key`` as an index of ``items`` (a dotted path gives ``"2"``); past the end appends."""
    try:
        index = int(key)
    except (TypeError, ValueError):
        raise KeyError(f"{key!r} is not a list index") from None
    if index == len(items):
        items.append({})
    return index


def set_in(data: Any, path: KeyPath, value: Any) -> Any:
    """``data`` with ``value`` at ``path`` (mappings made where missing; :data:`DELETE`
    removes the key); returns the new top (a new mapping when ``data`` was none)."""
    top = {} if data is None else data
    node = top
    for key in path[:-1]:
        if isinstance(node, list):
            key = _index(node, key)
        child = node[key] if isinstance(node, list) else node.get(key)
        if not isinstance(child, (dict, list)):
            if value is DELETE:
                return top
            child = {}
            node[key] = child
        node = child
    last = _index(node, path[-1]) if isinstance(node, list) else path[-1]
    if value is DELETE:
        if isinstance(node, dict):
            node.pop(last, None)
        elif isinstance(node, list) and isinstance(last, int) and -len(node) <= last < len(node):
            del node[last]
    else:
        node[last] = value
    return top


def _refusal(path: Path, exc: ConfigError) -> ConfigError:
    return ConfigError(f"{exc.detail}; not saved: the file is left as it is (fix it, or save "
                       f"under another name)", file=str(path), line=exc.line, key=exc.key)


def _read_document(path: Path) -> YamlText:
    """The existing file, parsed; a file that does not parse is refused, located."""
    text = read_text(path)
    try:
        return YamlText(text, str(path))
    except ConfigError as exc:
        raise _refusal(path, exc) from None


def update_yaml_file(path: str | Path, edit: Callable[[Any], Any],
                     check: Callable[[str, str], object] | None = None) -> str:
    """Apply ``edit`` to the plain data of the YAML file ``path`` and write the result back as
    the smallest edit of the file's text (comments, order, style and untouched numbers kept).

    ``edit`` receives a deep copy of the data (mappings, lists, scalars) and either changes it
    in place and returns None, or returns the new data. ``check(text, file)``, when given, is
    run on the new text before anything is written and may raise. The write is atomic.
    Returns the new text. :mod:`robopose.config.config_edits` gives the arm-aware form.

    Raises :class:`ConfigError` (located) when the file cannot be read or does not parse, or
    when the check refuses the result; the file is then left untouched.
    """
    path = Path(path)
    doc = _read_document(path)
    data = copy.deepcopy(doc.data)
    result = edit(data)
    new = data if result is None else result
    try:
        text = merge_text(doc, new)
    except CannotMerge as exc:
        raise ConfigError(f"cannot edit in place: {exc}", file=str(path)) from None
    if check is not None:
        check(text, str(path))
    if text != doc.text:
        write_text_atomic(path, text)
    return text


def set_values(data: Any, values: Mapping[str | KeyPath, Any]) -> Any:
    """``data`` with each key path of ``values`` set (dotted strings or tuples; missing
    mappings on the way are made; :data:`DELETE` removes the key)."""
    for key, value in values.items():
        data = set_in(data, _key_path(key), value if value is DELETE else copy.deepcopy(value))
    return data


def write_merged(path: str | Path, fresh: str,
                 data_for: Callable[[YamlText], tuple[Any, Mapping[str, str]]],
                 verify: Callable[[str], None]) -> str:
    """Write a model to ``path``: merged into the existing file's text when there is one,
    else ``fresh`` (the model's clean dump). ``data_for(doc)`` gives the data the file should
    hold, from the existing file (see :func:`reconcile`), and the renames to make in place;
    ``verify(text)`` raises when a merged text would not load back as the model. Returns the
    text written.

    A file that does not parse is refused (:class:`ConfigError` at its line, file untouched).
    When the merge cannot be made or does not verify, the user's file is kept as
    ``NAME.bak`` and ``fresh`` is written.
    """
    path = Path(path)
    target = write_target(path)
    if not target.exists():
        write_text_atomic(path, fresh)
        return fresh
    doc = _read_document(path)
    try:
        data, renames = data_for(doc)
        text = merge_text(doc, data, renames)
        verify(text)
    except (CannotMerge, ConfigError, ValueError):
        if doc.text.strip():
            write_text_atomic(target.with_name(target.name + ".bak"), doc.text)
        text = fresh
    if text != doc.text:
        write_text_atomic(path, text)
    return text


# -- reconciling the model's data with the file's ----------------------------------------------


def reconcile(new: Any, old: Any, raw: Any, renames: Mapping[str, str] | None = None) -> Any:
    """``new`` (the data of the model being saved) with every part equal to ``old`` (the data
    of the model the file loaded as, same layout) taken from ``raw`` (the file's own data):
    what the model did not change is written as the user wrote it, or left out where the file
    left it out. :data:`MISSING` for ``old`` or ``raw`` means there is none.

    ``renames`` (old name → new name) pairs renamed mapping keys and list items with a
    ``name``. Lists are paired item by item (by name, else by value).
    """
    renames = renames or {}
    if old is not MISSING and same(new, old):
        return raw
    if raw is MISSING or old is MISSING:
        return new
    if isinstance(new, dict) and isinstance(old, dict) and isinstance(raw, dict):
        inverse = {v: k for k, v in renames.items()}
        out: dict[Any, Any] = {}
        for key, value in new.items():
            was = key if key in old or key in raw else inverse.get(key, key)
            got = reconcile(value, old.get(was, MISSING), raw.get(was, MISSING), renames)
            if got is not MISSING:
                out[key] = got
        for key, value in raw.items():  # what the file states and the model data never does
            if key not in old and key not in new and renames.get(key, key) not in new:
                out[key] = value
        return out
    if isinstance(new, list) and isinstance(old, list) and isinstance(raw, list) \
            and len(old) == len(raw):
        pairs, _, _ = pair_items([ident(v, renames) for v in old], [ident(v, {}) for v in new])
        out_list = list(new)
        for i, j in pairs:
            got = reconcile(new[j], old[i], raw[i], renames)
            out_list[j] = new[j] if got is MISSING else got
        return out_list
    return new


def renamed_entries(old: Mapping[str, Any], new: Mapping[str, Any]) -> dict[str, str]:
    """Entries renamed between two ordered mappings (a rename, not a removal and an
    addition): a name gone from ``new`` paired with an added one holding an equal value when
    exactly one does, else with the added one at its position when the lengths agree."""
    gone = [k for k in old if k not in new]
    added = [k for k in new if k not in old]
    renames: dict[str, str] = {}
    for name in gone:
        equal = [k for k in added if k not in renames.values() and same(old[name], new[k])]
        if len(equal) == 1:
            renames[name] = equal[0]
    if len(old) == len(new):
        for o, n in zip(old, new):
            if o in gone and o not in renames and n in added and n not in renames.values():
                renames[o] = n
    return renames
