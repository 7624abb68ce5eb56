"""The editor's loop: events → commands (through the panels) → ``apply`` → the runner's effects
→ draw → flip.

Time comes from an injected ``clock`` and the loop stops after ``max_frames``, so tests and the
headless ``--frames N --screenshot`` mode run a fixed number of frames. Every piece of I/O
(files, the bus, rendering) is the :class:`~robopose.ui.runner.Runner`'s, so the ui does not
depend on the config layer or build a bus.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import pygame

from robopose.ui.input import InputMapper
from robopose.ui.panel import Panel
from robopose.ui.panels import PANELS
from robopose.ui.runner import Runner, Storage
from robopose.ui.spine import apply
from robopose.ui.state import EditorState
from robopose.ui.view import draw_editor

Clock = Callable[[], float]


@dataclass
class RunResult:
    state: EditorState
    frames: int
    frame_times: list[float]  # [s] of each frame's events → draw → flip, on the injected clock


def run(
    state: EditorState,
    *,
    runner: Runner | None = None,
    storage: Storage | None = None,
    max_frames: int | None = None,
    clock: Clock = time.monotonic,
    fps: float | None = 60.0,
    screenshot: Path | None = None,
    before_frame: Callable[[int, EditorState], None] | None = None,
    title: str = "robopose edit",
    panels: Sequence[Panel] = PANELS,
) -> RunResult:
    """Open the window and run the editor until it quits or ``max_frames`` have run.

    ``runner`` does the I/O (default: one with no bus and no animation files); ``storage``
    gives it the arm files. ``fps`` caps the frame rate (None: as fast as possible);
    ``before_frame(k, state)`` is called before frame ``k`` handles its events (tests and
    benchmarks post events there); ``screenshot`` saves the last frame as an image. The runner
    is closed at the end (the arm holds, the port closes).
    """
    runner = runner if runner is not None else Runner()
    if storage is not None:
        runner.storage = storage
    pygame.display.init()
    pygame.font.init()
    try:
        layout = state.layout
        window = pygame.display.set_mode((layout.width, layout.height), pygame.RESIZABLE)
        pygame.display.set_caption(title)
        pygame.key.set_repeat(300, 40)
        mapper = InputMapper(panels)
        state = runner.offer_recovery(state)
        pacer = pygame.time.Clock() if fps else None
        frames, times = 0, []
        while max_frames is None or frames < max_frames:
            if before_frame is not None:
                before_frame(frames, state)
            start = clock()
            for event in pygame.event.get():
                for command in mapper.translate(event, start, state):
                    state = apply(state, command)
                if state.effects:  # a save's outcome lands before the next event applies
                    state = runner.carry_out(state)
                if event.type == pygame.VIDEORESIZE:
                    window = pygame.display.get_surface()
            # In the same frame as the events: a stop reaches the bus before the next draw.
            state = runner.frame(state, start)
            draw_editor(window, state, panels=panels)
            pygame.display.flip()
            frames += 1
            times.append(clock() - start)
            if state.quit:
                break
            if pacer is not None and fps is not None:
                pacer.tick(fps)
        if screenshot is not None:
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            pygame.image.save(window, str(screenshot))
        return RunResult(state, frames, times)
    finally:
        runner.close()
        pygame.display.quit()
