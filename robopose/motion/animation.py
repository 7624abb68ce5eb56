"""An animation: what an animation file holds — a timeline, its arm, how it loops, its markers."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointTree, Pose
from robopose.motion.cartesian import StraightPaths
from robopose.motion.markers import Marker, ordered_markers
from robopose.motion.poses import PoseLibrary
from robopose.motion.timeline import Timeline, uniform_times

SEAM_TOLERANCE = 1e-9  # [rad or m] first and last poses closer than this count as equal


@dataclass(frozen=True)
class Loop:
    """How often the timeline plays: ``count`` times, or ``forever`` (count is then ignored)."""

    count: int = 1
    forever: bool = False

    def __post_init__(self) -> None:
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 1:
            raise ModelError(f"loop count must be an integer ≥ 1, got {self.count!r}")
        if self.forever and self.count != 1:
            object.__setattr__(self, "count", 1)

    @classmethod
    def once(cls) -> Loop:
        return cls()

    @classmethod
    def infinite(cls) -> Loop:
        return cls(forever=True)

    @property
    def repeats(self) -> bool:
        """True when the timeline plays more than once."""
        return self.forever or self.count > 1


@dataclass(frozen=True)
class Animation:
    """A timeline for one arm, with its loop settings.

    ``arm_path`` is the arm config as written in the file: relative to the animation file's
    folder (or absolute). ``source`` is the file the animation was loaded from or saved to,
    if any (not part of equality). ``duration`` is one pass of the timeline; :meth:`sample`
    samples one pass, :meth:`playback_time` maps a time since playback started onto it.
    ``paths`` are its straight-line segments (:mod:`robopose.motion.cartesian`): sampling
    includes them, solving each the first time a sample falls in it, and raises a
    :class:`~robopose.motion.cartesian.PathError` when a sample falls in one that cannot be
    followed (the pre-flight samples the whole pass, so it finds every such line).
    ``markers`` are its named times (:mod:`robopose.motion.markers`), any iterable given, held
    in time order; they do not change the motion.
    """

    arm_path: Path
    timeline: Timeline
    loop: Loop = field(default_factory=Loop)
    source: Path | None = field(default=None, compare=False)
    paths: StraightPaths = field(default_factory=StraightPaths)
    markers: tuple[Marker, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "arm_path", Path(self.arm_path))
        if self.source is not None:
            object.__setattr__(self, "source", Path(self.source))
        if not isinstance(self.timeline, Timeline):
            raise ModelError("an animation needs a Timeline")
        self.paths.validate(self.timeline)
        object.__setattr__(self, "markers", ordered_markers(self.markers))

    @property
    def resolved_arm_path(self) -> Path:
        """``arm_path`` resolved against the folder of ``source`` (as is without a source)."""
        if self.source is None or self.arm_path.is_absolute():
            return self.arm_path
        return self.source.parent / self.arm_path

    @property
    def tree(self) -> JointTree:
        return self.timeline.tree

    @property
    def library(self) -> PoseLibrary:
        return self.timeline.library

    @property
    def duration(self) -> float:
        """One pass of the timeline [s]."""
        return self.timeline.duration

    @property
    def playback_duration(self) -> float:
        """All passes [s]; ``inf`` when looping forever."""
        return math.inf if self.loop.forever else self.duration * self.loop.count

    def playback_time(self, t: float) -> float:
        """The timeline time [s] shown ``t`` seconds after playback started, loops applied."""
        if math.isnan(t):
            raise ModelError("a playback time must be a number of seconds, got nan")
        d = self.duration
        if t <= 0.0 or d <= 0.0:
            return 0.0
        if t >= self.playback_duration:
            return d
        return math.fmod(t, d)

    def sample(self, t: float) -> Pose:
        """The pose at timeline time ``t`` [s] (one pass; see :meth:`playback_time`)."""
        if not self.paths:
            return self.timeline.sample(t)
        return Pose(self.tree.names, self.sample_many([t])[0], tree=self.tree)

    def sample_many(self, times) -> np.ndarray:
        """Joint values (T, N) at timeline ``times`` [s], straight-line segments included."""
        times = np.asarray(times, dtype=float)
        return self.paths.overlay(self.timeline, times, self.timeline.sample_many(times))

    def sample_uniform(self, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
        """One pass sampled every ``1/rate_hz`` s: ``(times, q)``."""
        if not self.paths:
            return self.timeline.sample_uniform(rate_hz)
        times = uniform_times(self.duration, rate_hz)
        return times, self.sample_many(times)

    @property
    def first_pose(self) -> Pose:
        """Where the animation starts (the driver's soft start goes here)."""
        return self.sample(0.0)

    @property
    def last_pose(self) -> Pose:
        return self.sample(self.duration)

    def seam_warning(self) -> str | None:
        """A message when the animation repeats but its last pose is not its first, so every
        repeat would jump; ``None`` when the loop is seamless or does not repeat."""
        if not self.loop.repeats or not len(self.timeline):
            return None
        gap = np.abs(self.last_pose.q - self.first_pose.q)
        bad = [f"{n} ({g:.4g})" for n, g in zip(self.tree.names, gap) if not g <= SEAM_TOLERANCE]
        if not bad:
            return None
        return ("the loop is not seamless: the last pose differs from the first in "
                + ", ".join(bad) + "; each repeat jumps")

    def with_timeline(self, timeline: Timeline) -> Animation:
        """The animation over ``timeline`` (an edit of its own): straight segments carried
        (:meth:`~robopose.motion.cartesian.StraightPaths.carried`), markers kept where they
        are (a key moved in time leaves them; a retime moves them, see
        :meth:`~robopose.motion.retime.RetimeResult.applied_to`)."""
        return replace(self, timeline=timeline, paths=self.paths.carried(self.timeline, timeline))

    def with_loop(self, loop: Loop) -> Animation:
        return replace(self, loop=loop)

    def with_markers(self, markers: Iterable[Marker]) -> Animation:
        """The animation with these markers (put in time order; names must be unique)."""
        return replace(self, markers=tuple(markers))
