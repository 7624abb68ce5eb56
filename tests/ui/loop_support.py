"""Pieces every test of the editor's real loop uses: a clock that moves on by a fixed step each
time it is read, and a key press posted as SDL posts it (KEYDOWN, then TEXTINPUT for text)."""

import pygame


class FakeClock:
    """The loop's clock: ``step`` [s] further each time it is read (1/60: one frame at 60 Hz;
    0.5 keeps two presses in successive frames from making a double-click)."""

    def __init__(self, step: float = 1 / 60) -> None:
        self.t, self.step = 0.0, step

    def __call__(self) -> float:
        self.t += self.step
        return self.t


def key(k: int, text: str = "", mod: int = 0) -> None:
    """Post a key press; with ``text``, the TEXTINPUT SDL sends after it."""
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))
    if text:
        pygame.event.post(pygame.event.Event(pygame.TEXTINPUT, text=text))


def drive(state, frames, *, step: float = 1 / 60, max_frames: int | None = None,
          with_state: bool = False, **kwargs):
    """Run the editor's real loop, ``frames[k]`` posting frame ``k``'s events before it (None:
    none; given the state the frame begins with when ``with_state``), on a :class:`FakeClock`
    of ``step``, for ``max_frames`` frames (default: one more than ``frames``); ``kwargs`` go to
    :func:`robopose.ui.app.run`. Returns the states each frame began with and the run's result.
    No modifier is held at first (SDL keeps those of an earlier window)."""
    from robopose.ui.app import run

    seen = []

    def script(frame, s):
        seen.append(s)
        if frame == 0:
            pygame.key.set_mods(0)
        if frame < len(frames) and frames[frame] is not None:
            if with_state:
                frames[frame](s)
            else:
                frames[frame]()

    result = run(state, max_frames=len(frames) + 1 if max_frames is None else max_frames,
                 clock=FakeClock(step), fps=None, before_frame=script, **kwargs)
    return seen, result
