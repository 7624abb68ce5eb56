"""A key frame, and what a joint's tangent at one is.

A key frame sits at ``time`` [s] and names a pose: a (possibly masked) :class:`PartialPose`
or the name of a pose in a timeline's library. It holds that pose for ``hold`` [s], then moves
to the next key frame along its ``interpolation``; where that is smooth, its ``tangents``
(:mod:`robopose.motion.tangents`) may set the curve's slope at the key per joint.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import NamedTuple

from robopose.errors import ModelError
from robopose.motion.bounds import require_time
from robopose.motion.interpolation import Interpolation
from robopose.motion.poses import PartialPose
from robopose.motion.tangents import NO_TANGENTS, TangentMap, TangentMode, stretch_factors

MIN_SEGMENT = 1e-6  # [s] the shortest motion between two key frames


@dataclass(frozen=True)
class Keyframe:
    """A key frame: at ``time`` [s] the arm is at ``pose`` (a partial pose, or a library
    pose name), stays there for ``hold`` [s], then follows ``interpolation`` to the next key.

    ``tangents`` holds the joints whose tangent at this key is not auto-clamped (a mapping of
    joint name to :class:`~robopose.motion.tangents.Tangent`, made a ``TangentMap``). A
    timeline drops the entries of joints the key does not set."""

    time: float
    pose: PartialPose | str
    interpolation: Interpolation = Interpolation.SMOOTH
    hold: float = 0.0
    tangents: TangentMap = field(default=NO_TANGENTS)

    def __post_init__(self) -> None:
        time = require_time(self.time, "key frame time")
        hold = require_time(self.hold, f"the hold of the key frame at {time:g} s")
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "hold", hold)
        object.__setattr__(self, "interpolation", Interpolation(self.interpolation))
        if not isinstance(self.tangents, TangentMap):
            object.__setattr__(self, "tangents", TangentMap(self.tangents))
        if not isinstance(self.pose, (PartialPose, str)) or self.pose == "":
            raise ModelError("a key frame's pose is a PartialPose or a pose name")

    @property
    def departure(self) -> float:
        """When the motion to the next key starts: ``time + hold`` [s]."""
        return self.time + self.hold


class KeyTangent(NamedTuple):
    """A joint's tangent at a key as the curve has it: the stored ``mode`` and the slopes
    [unit/s] the curve arrives with (``in_slope``) and leaves with (``out_slope``)."""

    mode: TangentMode
    in_slope: float
    out_slope: float


def reshaped(old: Sequence[Keyframe], poses: Sequence[PartialPose],
             new: Sequence[Keyframe]) -> list[Keyframe]:
    """``new`` (the key frames ``old``, retimed; ``poses`` their resolved poses) with every
    tangent slope scaled by how much the motion on its side was sped up, so each segment keeps
    its shape (see :meth:`~robopose.motion.tangents.Tangent.scaled`)."""
    old_times = [k.time for k in old]
    old_departures = [k.departure for k in old]
    new_times = [k.time for k in new]
    new_departures = [k.departure for k in new]
    out = list(new)
    for i, key in enumerate(new):
        if not key.tangents:
            continue
        scaled = {}
        for joint, tangent in key.tangents.items():
            sets = [joint in p for p in poses]
            f_in, f_out = stretch_factors(old_times, old_departures, sets, new_times, new_departures, i)
            scaled[joint] = tangent.scaled(f_in, f_out)
        out[i] = replace(key, tangents=TangentMap(scaled))
    return out
