"""The value types of a run of :func:`~robopose.drivers.player.play` or
:func:`~robopose.drivers.player.move_to`: its phases, options, progress and report."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from robopose.drivers.pacing import TimingStats
from robopose.drivers.stream_types import EndAction, StreamReport
from robopose.errors import BusError
from robopose.model import Pose
from robopose.motion import Loop

__all__ = ["Phase", "PlayOptions", "PlaybackReport", "Progress"]


class Phase(Enum):
    SOFT_START = "soft start"
    ANIMATION = "animation"
    BRAKE = "braking"
    SOFT_STOP = "soft stop"
    MOVE = "move"


@dataclass(frozen=True)
class PlayOptions:
    """``speed`` scales playback time (2: twice as fast); ``loop`` overrides the animation's;
    ``exit_pose`` is where the soft stop goes (default: the arm's ``rest`` pose; ``None`` with
    ``soft_stop=False`` ends where the animation ends); ``transition_speed`` ∈ (0, 1] scales the
    caps for the soft start and stop; ``end`` holds or releases torque at the end."""

    speed: float = 1.0
    loop: Loop | None = None
    exit_pose: Pose | None = None
    soft_stop: bool = True
    transition_speed: float = 0.5
    end: EndAction = EndAction.HOLD

    def __post_init__(self) -> None:
        if not (math.isfinite(self.speed) and self.speed > 0):
            raise ValueError(f"speed must be a positive number, got {self.speed!r}")


@dataclass(frozen=True)
class Progress:
    """Where a run is: ``phase``, ``time`` [s] into it of ``duration`` [s] (``inf`` for an
    endless loop), the measured pose."""

    phase: Phase
    time: float
    duration: float
    measured: Pose


@dataclass(frozen=True)
class PlaybackReport:
    """The outcome of a run: timing, stream counters, how long each phase lasted [s], whether
    it was interrupted (a soft stop), ``halted`` (an emergency stop from another thread),
    ``refused`` (a stop was requested before the run began, so nothing moved; ``halted`` is
    then true too), ``held`` (a further stop request while it was stopping held the arm at
    once), the fault that ended it (``None`` when it ended normally), and ``collision``: why a
    run was refused because part of it collides (then ``refused`` is set; nothing was sent)."""

    timing: TimingStats
    stream: StreamReport
    phases: tuple[tuple[Phase, float], ...]
    interrupted: bool
    fault: BusError | None
    halted: bool = False
    refused: bool = False
    held: bool = False
    collision: str | None = None

    @property
    def ok(self) -> bool:
        return self.fault is None and self.collision is None

    def format(self) -> str:
        """The statistics as labelled lines."""
        s, t = self.stream, self.timing
        joint, worst, unit = s.worst()
        lines = [
            "phases    " + ", ".join(f"{p.value} {d:.2f} s" for p, d in self.phases),
            f"rate      {t.achieved_hz:.1f} Hz (asked {t.rate_hz:g} Hz), {t.ticks} ticks in "
            f"{t.elapsed:.2f} s",
            f"jitter    p50 {t.jitter_p50 * 1e3:.3f} ms, p99 {t.jitter_p99 * 1e3:.3f} ms, "
            f"max {t.jitter_max * 1e3:.3f} ms; {t.late} late ticks (> 2 ms), {t.skipped} skipped",
            f"bus       {'fast sync read' if s.fast_read else 'sync read'}; {s.retries} retries, "
            f"{s.missed_replies} missed replies"
            + (f", watchdog re-armed {s.watchdog_rearms}× after pauses" if s.watchdog_rearms else "")
            + (f", led in {s.lead_ins}× from the measured pose after pauses" if s.lead_ins else "")
            + ("; servo-side velocity caps in force" if s.servo_caps else "")
            + (f"; held {s.collision_stops}× short of a collision" if s.collision_stops else ""),
            "clamps    " + s.clamps.format().removeprefix("clamps: "),
            f"tracking  worst {worst:.4g} {unit} ({joint}), present vs the previous tick's goal",
        ]
        if self.interrupted:
            last = self.phases[-1][0] if self.phases else None
            ends = {Phase.SOFT_STOP: "blended to the exit pose", Phase.BRAKE: "braked to rest"}
            how = ("held where it was on a second stop request" if self.held else
                   ends.get(last, "held where it was") if last is not None else "held where it was")
            lines.append(f"stopped   interrupted: {how}")
        if self.collision is not None:
            lines.append(f"refused   {self.collision}; nothing moved")
        elif self.refused:
            lines.append("stopped   before the run began: a stop was already requested, nothing moved")
        elif self.halted:
            lines.append("stopped   emergency stop: the arm holds where it was")
        if self.fault is not None:
            lines.append(f"FAULT     {self.fault}")
        return "\n".join(lines)
