"""XML for the URDF importer: elements that remember their line, and nothing dangerous.

ElementTree forgets line numbers, so the tree is built from expat's events, without
recursion. Document type declarations are refused outright: a URDF never needs one, and
they are how XML entity bombs ("billion laughs") and external entities get in. Nesting depth
and the number of elements are capped (:mod:`robopose.config.limits`).
"""

from __future__ import annotations

import xml.parsers.expat
from dataclasses import dataclass, field

from robopose.config.limits import MAX_XML_DEPTH, MAX_XML_ELEMENTS
from robopose.errors import ConfigError


@dataclass
class Element:
    """An XML element: its tag, attributes, 1-based line, children in document order, and
    the file it came from when that is not the document's (an expanded xacro's includes)."""

    tag: str
    attrs: dict[str, str]
    line: int
    children: list[Element] = field(default_factory=list)
    file: str | None = None

    def find(self, tag: str) -> Element | None:
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list[Element]:
        return [c for c in self.children if c.tag == tag]


def parse_xml(text: str, file: str, root_tag: str) -> Element:
    """The root element of ``text``, which must be ``<root_tag>``; errors are located."""
    parser = xml.parsers.expat.ParserCreate()
    parser.SetParamEntityParsing(xml.parsers.expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[Element] = []
    roots: list[Element] = []
    count = 0

    def refuse(message: str) -> ConfigError:
        return ConfigError(message, file=file, line=parser.CurrentLineNumber)

    def start(tag: str, attrs: dict[str, str]) -> None:
        nonlocal count
        count += 1
        if count > MAX_XML_ELEMENTS:
            raise refuse(f"XML: more than {MAX_XML_ELEMENTS:,} elements")
        if len(stack) >= MAX_XML_DEPTH:
            raise refuse(f"XML: elements nested more than {MAX_XML_DEPTH} levels deep")
        element = Element(tag, attrs, parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(element)
        stack.append(element)

    def end(tag: str) -> None:
        stack.pop()

    def doctype(name, system_id, public_id, has_internal_subset) -> None:
        raise refuse("XML: document type declarations (<!DOCTYPE ...>) are not accepted in "
                     "a URDF; they can define entities that expand without bound")

    def entity(name, *rest) -> None:
        raise refuse(f"XML: entity declaration {name!r} refused")

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = entity
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise ConfigError(f"XML: {xml.parsers.expat.ErrorString(exc.code)}",
                          file=file, line=exc.lineno) from None
    if not roots or roots[0].tag != root_tag:
        raise ConfigError(f"expected a <{root_tag}> element", file=file, line=1)
    return roots[0]
