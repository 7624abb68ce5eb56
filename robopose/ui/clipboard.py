"""The clipboard the runner copies to and pastes from: the :class:`Clipboard` protocol and one
of the editor's own (tests, and where the system has none). The desktop's is
:class:`robopose.ui.system_clipboard.SystemClipboard`; this module needs no pygame."""

from __future__ import annotations

from typing import Protocol


class Clipboard(Protocol):
    def put(self, text: str) -> bool:
        """Hold ``text``; ``True`` when the system's clipboard took it (else only this one)."""
        ...

    def get(self) -> str | None:
        """The text held now, ``None`` when there is none."""
        ...


class MemoryClipboard:
    """A clipboard of the editor's own (tests, and where the system has none)."""

    def __init__(self) -> None:
        self.text: str | None = None

    def put(self, text: str) -> bool:
        self.text = text
        return False

    def get(self) -> str | None:
        return self.text
