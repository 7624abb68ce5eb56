"""Draw the whole editor window from a state: each panel in turn, bottom up.

Reads the state, never changes it.
"""

from __future__ import annotations

from collections.abc import Sequence

import pygame

from robopose.ui.draw.style import DEFAULT_THEME, Theme
from robopose.ui.panel import Panel
from robopose.ui.panels import PANELS
from robopose.ui.state import EditorState


def draw_editor(surface: pygame.Surface, state: EditorState, theme: Theme = DEFAULT_THEME,
                panels: Sequence[Panel] = PANELS) -> None:
    """Draw the editor window for ``state`` onto ``surface`` (the window, or any Surface):
    every panel that is shown (its ``rect`` is not None), in order."""
    for panel in panels:
        if panel.rect(state) is not None:
            panel.draw(surface, state, theme)
