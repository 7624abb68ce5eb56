"""The transport, like a media player's: a play range (in and out points), a loop range, frame
stepping and the time the playhead runs to next. Pure functions of times [s]; no pygame.

The play range bounds what Play plays: it starts at the in point and stops at the out point (the
whole animation when unset). The loop range is what a looping animation repeats (the play range,
or the whole animation, when unset). Frames are :data:`FRAME_S` (1/30 s): the animation format
has no frame rate of its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robopose.ui.timeline.dope_state import FRAME_S


@dataclass(frozen=True)
class Transport:
    """In and out points of the play range and of the loop range [s]; None: unset."""

    play_in: float | None = None
    play_out: float | None = None
    loop_in: float | None = None
    loop_out: float | None = None

    def play_range(self, duration: float) -> tuple[float, float]:
        """Where Play starts and stops [s], within ``[0, duration]``."""
        lo = 0.0 if self.play_in is None else min(max(self.play_in, 0.0), duration)
        hi = duration if self.play_out is None else min(max(self.play_out, 0.0), duration)
        return (lo, hi) if hi > lo else (0.0, duration)

    def loop_range(self, duration: float) -> tuple[float, float]:
        """What a looping animation repeats [s]: the loop range, else the play range."""
        if self.loop_in is None and self.loop_out is None:
            return self.play_range(duration)
        lo = 0.0 if self.loop_in is None else min(max(self.loop_in, 0.0), duration)
        hi = duration if self.loop_out is None else min(max(self.loop_out, 0.0), duration)
        return (lo, hi) if hi > lo else self.play_range(duration)


def with_point(transport: Transport, loop: bool, out: bool, t: float) -> Transport:
    """``transport`` with its play (or loop) range's in (or out) point at ``t`` [s]; an in point
    after the out point (or an out point before the in point) clears the other end."""
    lo, hi = (transport.loop_in, transport.loop_out) if loop else (transport.play_in,
                                                                   transport.play_out)
    if out:
        hi = t
        lo = None if lo is not None and lo >= t else lo
    else:
        lo = t
        hi = None if hi is not None and hi <= t else hi
    if loop:
        return Transport(transport.play_in, transport.play_out, lo, hi)
    return Transport(lo, hi, transport.loop_in, transport.loop_out)


def step_frames(t: float, frames: int) -> float:
    """``t`` [s] moved by ``frames`` frames onto the frame grid (never below 0)."""
    k = math.floor(t / FRAME_S + 1e-6) if frames > 0 else math.ceil(t / FRAME_S - 1e-6)
    return max(0.0, (k + frames) * FRAME_S)


def start_time(transport: Transport, duration: float, t: float) -> float:
    """Where Play starts from the playhead at ``t`` [s]: there, unless it stands outside the
    play range or at its end (then at the in point)."""
    lo, hi = transport.play_range(duration)
    return lo if t < lo - 1e-9 or t >= hi - 1e-9 else t


def advanced(transport: Transport, duration: float, repeats: bool, t: float,
             dt: float) -> tuple[float, bool]:
    """The playhead after ``dt`` [s] from ``t`` and whether it still plays: within the loop
    range it wraps when the animation repeats, else it stops at the play range's end."""
    new = t + dt
    if repeats:
        lo, hi = transport.loop_range(duration)
        if new >= hi and hi > lo and t >= lo - 1e-9:
            return lo + math.fmod(new - lo, hi - lo), True
        if new >= hi:
            return (lo, True) if hi > lo else (hi, False)
        return new, True
    _, hi = transport.play_range(duration)
    if new >= hi:
        return hi, False
    return new, True
