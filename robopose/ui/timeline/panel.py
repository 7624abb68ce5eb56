"""The timeline strip under the viewport as a panel: its keys, the pointer on it (a press
scrubs or grabs a key; the drag follows the pointer anywhere until released), its drawing."""

from __future__ import annotations

import pygame

from robopose.ui.commands import Command
from robopose.ui.draw.style import Theme
from robopose.ui.panel import Help, Key, Pointer, PointerKind, Rect, in_rect
from robopose.ui.state import EditorState
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline.keys import HELP, timeline_keys
from robopose.ui.timeline.layout import StripLayout
from robopose.ui.timeline.view import draw_timeline


def strip_layout(state: EditorState) -> StripLayout:
    return StripLayout(*state.layout.strip)


class TimelineStrip:
    help: Help = HELP
    interactive = True

    def rect(self, state: EditorState) -> Rect | None:
        return state.layout.strip if state.layout.timeline_height > 0 else None

    def key(self, key: Key, state: EditorState) -> list[Command] | None:
        return timeline_keys(key, state)

    def pointer(self, pointer: Pointer, state: EditorState) -> list[Command] | None:
        x, y = pointer.x, pointer.y
        if state.timeline.drag is not None:
            if pointer.kind is PointerKind.MOTION:
                return [tc.StripMotion(x, y, strip_layout(state))]
            if pointer.kind is PointerKind.RELEASE:
                return [tc.StripRelease()]
        if pointer.kind is PointerKind.PRESS and in_rect(self.rect(state), x, y):
            return [tc.StripPress(x, y, strip_layout(state), pointer.shift)]
        return None

    def draw(self, surface: pygame.Surface, state: EditorState, theme: Theme) -> None:
        x, y, w, h = state.layout.strip
        draw_timeline(surface, state.timeline, StripLayout(x, y, min(w, surface.get_width() - x),
                                                           h), theme)
