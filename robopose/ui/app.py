"""The editor's loop: events → commands → state → effects (file I/O) → draw → flip.

Time comes from an injected ``clock`` and the loop stops after ``max_frames``, so tests and the
headless ``--frames N --screenshot`` mode run a fixed number of frames. File formats come in
through :class:`Storage`, so the ui does not depend on the config layer.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import pygame

from robopose.config.files import read_text
from robopose.errors import RoboposeError
from robopose.model import Arm
from robopose.motion import Animation
from robopose.ui import commands as c
from robopose.ui.commands import apply
from robopose.ui.editor import recovery
from robopose.ui.input import InputMapper
from robopose.ui.state import Document, EditorState, EffectKind
from robopose.ui.view import draw_editor

if TYPE_CHECKING:
    from robopose.ui.runner import PanelRuntime

Clock = Callable[[], float]


class Storage(Protocol):
    """How arms (and, for the recovery file, animations) are written and read:
    ``robopose.config`` provides these."""

    def save_arm(self, arm: Arm, path: Path) -> Arm: ...

    def dump_arm(self, arm: Arm) -> str: ...

    def parse_arm(self, text: str) -> Arm: ...

    def dump_animation(self, animation: Animation) -> str: ...

    def parse_animation(self, text: str, arm: Arm) -> Animation: ...


@dataclass
class RunResult:
    state: EditorState
    frames: int
    frame_times: list[float]  # [s] of each frame's events → draw → flip, on the injected clock


def perform(state: EditorState, storage: Storage | None) -> EditorState:
    """Carry out the state's pending effects and feed their outcome back as commands.

    An outcome may ask for more effects (a save discards the recovery file); they run too.
    """
    while state.effects:
        effects, state = state.effects, replace(state, effects=())
        for effect in effects:
            try:
                if effect.kind is EffectKind.SAVE:
                    if storage is None:
                        raise RoboposeError("saving is not available here")
                    written = storage.save_arm(effect.arm, effect.path)
                    doc = Document(written, state.doc.pose, state.doc.targets)
                    state = apply(state, c.Saved(doc))
                elif effect.kind is EffectKind.AUTOSAVE and storage is not None:
                    text = recovery.encode(effect.doc, storage.dump_arm, effect.animation,
                                           storage.dump_animation)
                    recovery.write_atomic(effect.path, text)
                elif effect.kind is EffectKind.DISCARD:
                    effect.path.unlink(missing_ok=True)
            except (RoboposeError, OSError) as exc:
                state = apply(state, c.Failed(f"{effect.kind.value} failed: {exc}"))
    return state


def offer_recovery(state: EditorState, storage: Storage | None) -> EditorState:
    """At start: when a readable recovery file exists, ask whether to restore it (a damaged
    animation in it is left out, with a note; the document is still offered)."""
    path = state.recovery
    if path is None or storage is None or not path.exists():
        return state
    try:
        text = read_text(path)
        doc = recovery.decode(text, storage.parse_arm, str(path))
    except (RoboposeError, OSError) as exc:
        return replace(state, message=f"ignored the recovery file: {exc}")
    try:
        animation = recovery.decode_animation(text, doc.arm, storage.parse_animation, str(path))
    except RoboposeError as exc:
        animation, state = None, replace(state, message=f"left out of the recovery: {exc}")
    current = state.timeline.animation if state.timeline is not None else None
    if doc == state.doc and (animation is None or animation == current):
        return state
    return apply(state, c.OfferRestore(doc, animation))


def run(
    state: EditorState,
    *,
    storage: Storage | None = None,
    max_frames: int | None = None,
    clock: Clock = time.monotonic,
    fps: float | None = 60.0,
    screenshot: Path | None = None,
    before_frame: Callable[[int, EditorState], None] | None = None,
    title: str = "robopose edit",
    runtime: PanelRuntime | None = None,
) -> RunResult:
    """Open the window and run the editor until it quits or ``max_frames`` have run.

    ``fps`` caps the frame rate (None: as fast as possible); ``before_frame(k, state)`` is called
    before frame ``k`` handles its events (tests and benchmarks post events there);
    ``screenshot`` saves the last frame as an image. ``runtime`` does the timeline and
    hardware panels' I/O each frame (bus, animation files, rendering); it is closed at the end.
    """
    pygame.display.init()
    pygame.font.init()
    try:
        layout = state.layout
        window = pygame.display.set_mode((layout.width, layout.height), pygame.RESIZABLE)
        pygame.display.set_caption(title)
        pygame.key.set_repeat(300, 40)
        mapper = InputMapper()
        state = offer_recovery(state, storage)
        pacer = pygame.time.Clock() if fps else None
        frames, times = 0, []
        while max_frames is None or frames < max_frames:
            if before_frame is not None:
                before_frame(frames, state)
            start = clock()
            for event in pygame.event.get():
                for command in mapper.translate(event, start, state):
                    state = apply(state, command)
                if state.effects:
                    state = perform(state, storage)
                if event.type == pygame.VIDEORESIZE:
                    window = pygame.display.get_surface()
            state = perform(apply(state, c.Tick(start)), storage)
            if runtime is not None:  # in the same frame as the events: a stop lands at once
                state = runtime.frame(state, start)
            draw_editor(window, state)
            pygame.display.flip()
            frames += 1
            times.append(clock() - start)
            if state.quit:
                break
            if pacer is not None:
                pacer.tick(fps)
        if screenshot is not None:
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            pygame.image.save(window, str(screenshot))
        return RunResult(state, frames, times)
    finally:
        if runtime is not None:
            runtime.close()
        pygame.display.quit()
