"""Rendering the animation to PNG frames from the editor, a few frames per editor frame.

The frames come from :func:`robopose.ui.draw.render.iter_frames`, the renderer ``robopose render``
uses, and are named the same way; the editor keeps drawing between them, so the progress bar
moves and STOP stays responsive.
"""

from __future__ import annotations

from pathlib import Path

import pygame

from robopose.motion import Animation
from robopose.ui.draw.render import FRAME_PATTERN, RenderSettings, frame_times, iter_frames


class RenderJob:
    """Writes ``animation`` as ``frame_00000.png``... into ``folder``, :meth:`step` by step."""

    def __init__(self, animation: Animation, folder: Path,
                 settings: RenderSettings | None = None) -> None:
        self.settings = settings or RenderSettings()
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        duration = animation.duration
        self.total = len(frame_times(duration, self.settings.fps))
        self.done = 0
        self._frames = iter_frames(animation.tree, animation.sample, duration, self.settings)

    @property
    def finished(self) -> bool:
        return self.done >= self.total

    def step(self, frames: int = 2) -> tuple[int, int]:
        """Render and write up to ``frames`` more; returns (frames done, total)."""
        for _ in range(frames):
            try:
                _, surface = next(self._frames)
            except StopIteration:
                self.done = self.total
                break
            pygame.image.save(surface, str(self.folder / FRAME_PATTERN.format(self.done)))
            self.done += 1
        return self.done, self.total
