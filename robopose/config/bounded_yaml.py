"""PyYAML's safe loader with bounds on what one document may cost.

YAML anchors let a few hundred bytes stand for billions of values (``&a [*b, *b, ...]``
nested a few times), an anchor used inside itself makes a structure that never ends, and
thousands of nested brackets exhaust the stack of whatever walks the result. The composer
here refuses each of those while the document is being composed, before anything is built:

- nesting deeper than :data:`~robopose.config.limits.MAX_YAML_DEPTH`;
- more than :data:`~robopose.config.limits.MAX_YAML_NODES` values, counting every alias as
  the whole subtree it stands for (what a walk of the loaded data would visit);
- more than :data:`~robopose.config.limits.MAX_YAML_ALIASES` aliases, and any alias used
  inside the node it names.

Each refusal is a :class:`~robopose.errors.ConfigError` at the line where the limit was
crossed. Numbers with an exponent and no dot (``1e-3``) are floats, as in YAML 1.2 and
Python (PyYAML's YAML 1.1 rules made them strings). libyaml's event parser is used where
PyYAML has it (several times faster); the composing, and so every check, is the Python code
below either way.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import yaml
from yaml.composer import Composer
from yaml.constructor import SafeConstructor
from yaml.events import AliasEvent, Event, MappingStartEvent, SequenceStartEvent
from yaml.resolver import Resolver

from robopose.config.limits import MAX_YAML_ALIASES, MAX_YAML_DEPTH, MAX_YAML_NODES
from robopose.errors import ConfigError

try:
    from yaml._yaml import CParser as _Parser  # what yaml.cyaml builds its loaders on

    _LIBYAML = True
except ImportError:  # PyYAML built without libyaml
    _LIBYAML = False
    from yaml.parser import Parser as _ParserOnly
    from yaml.reader import Reader
    from yaml.scanner import Scanner

    class _Parser(Reader, Scanner, _ParserOnly):  # type: ignore[no-redef]
        def __init__(self, stream: str) -> None:
            Reader.__init__(self, stream)
            Scanner.__init__(self)
            _ParserOnly.__init__(self)


class _BoundedComposer(Composer):
    """PyYAML's composer, counting depth, values and aliases as it goes."""

    peek_event: Callable[[], Event]  # from the parser it is mixed with

    def _start_bounds(self, file: str) -> None:
        self._file = file
        self._depth = 0
        self._aliases = 0
        self._total = 0  # values so far, aliases expanded
        self._sums: list[int] = [0]  # values inside each open collection
        self._weights: dict[str, int] = {}  # anchor -> values its node stands for
        self._open: set[str] = set()  # anchors of collections still being composed

    def _refuse(self, message: str, mark) -> ConfigError:
        line = mark.line + 1 if mark is not None else None
        return ConfigError(message, file=self._file, line=line)

    def _count(self, own: int, weight: int, mark) -> None:
        """Count ``own`` new values, and ``weight`` in the enclosing collection."""
        self._total += own
        self._sums[-1] += weight
        if self._total > MAX_YAML_NODES:
            raise self._refuse(f"YAML: more than {MAX_YAML_NODES:,} values (aliases counted "
                               f"as what they stand for)", mark)

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, AliasEvent):
            alias = event.anchor or ""  # an alias always names its anchor
            if alias in self._open:
                raise self._refuse(f"YAML: alias *{alias} is used inside its own anchor "
                                   f"&{alias} (a recursive structure)", event.start_mark)
            self._aliases += 1
            if self._aliases > MAX_YAML_ALIASES:
                raise self._refuse(f"YAML: more than {MAX_YAML_ALIASES:,} aliases",
                                   event.start_mark)
            node = super().compose_node(parent, index)  # an undefined alias raises here
            weight = self._weights[alias]
            self._count(weight, weight, event.start_mark)
            return node
        collection = isinstance(event, (SequenceStartEvent, MappingStartEvent))
        anchor = getattr(event, "anchor", None)  # collections and scalars may have one
        if collection:
            if self._depth >= MAX_YAML_DEPTH:
                raise self._refuse(f"YAML: nested more than {MAX_YAML_DEPTH} levels deep",
                                   event.start_mark)
            self._depth += 1
            self._sums.append(0)
            if anchor is not None:
                self._open.add(anchor)
        node = super().compose_node(parent, index)
        weight = 1
        if collection:
            self._depth -= 1
            weight += self._sums.pop()
            self._open.discard(anchor)
        if anchor is not None:
            self._weights[anchor] = weight
        self._count(1, weight, event.start_mark)
        return node


class _Resolver(Resolver):
    """PyYAML's resolver, plus the exponent floats YAML 1.2 and Python read (``1e-3``,
    ``2E5``): YAML 1.1 wants a dot and a signed exponent, so ``1e-3`` was a string."""


_Resolver.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


class BoundedLoader(_BoundedComposer, _Parser, SafeConstructor, _Resolver):
    """A safe YAML loader for one document of ``text`` from ``file`` (for messages)."""

    def __init__(self, text: str, file: str = "<string>") -> None:
        _Parser.__init__(self, text)
        _BoundedComposer.__init__(self)
        SafeConstructor.__init__(self)
        _Resolver.__init__(self)
        self._start_bounds(file)


def located_yaml_error(exc: yaml.YAMLError, text: str, file: str) -> ConfigError:
    """A PyYAML error as a ConfigError at its line (reader errors carry an offset only)."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        return ConfigError(f"YAML syntax: {exc.problem or exc}", file=file, line=line)
    position = getattr(exc, "position", None)
    if isinstance(position, int) and position >= 0:
        reason = getattr(exc, "reason", None) or "unreadable"
        character = getattr(exc, "character", None)
        code = ord(character) if isinstance(character, str) and len(character) == 1 else character
        what = f" (#x{code:04x})" if isinstance(code, int) else ""
        # libyaml counts in UTF-8 bytes, PyYAML's own reader in characters
        before = text.encode("utf-8")[:position].count(b"\n") if _LIBYAML else \
            text.count("\n", 0, position)
        return ConfigError(f"YAML: {reason}{what}", file=file, line=before + 1)
    return ConfigError(f"YAML: {exc}", file=file)


def load_yaml(text: str, file: str = "<string>"):
    """The plain data of one YAML document, within the bounds above; errors are located."""
    loader = None
    try:
        loader = BoundedLoader(text, file)  # PyYAML's own reader checks the text here
        node = loader.get_single_node()
        return None if node is None else loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise located_yaml_error(exc, text, file) from None
    except RecursionError:  # a key built from a deep structure; the depth cap bounds it
        raise ConfigError("YAML: nested too deeply", file=file) from None
    finally:
        if loader is not None:
            loader.dispose()
