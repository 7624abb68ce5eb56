"""Where a time goes when a timeline is retimed: markers move with the stretched motion.

A retime (:func:`~robopose.motion.retime.retime`) keeps the key frames and their holds and
stretches the motion between them. A time on a key stays on that key, a time inside a hold
keeps its place in the hold, a time inside a motion segment keeps its fraction of the
segment, and a time after the last key keeps its distance from it.
"""

from __future__ import annotations

from robopose.motion.bounds import MAX_TIME
from robopose.motion.markers import Marker
from robopose.motion.timeline import Timeline


def moved_time(before: Timeline, after: Timeline, t: float) -> float:
    """The time [s] on ``after`` that ``t`` [s] on ``before`` becomes, ``after`` being
    ``before`` with its keys retimed (the same keys and holds; a timeline with other keys
    leaves ``t`` where it is)."""
    old, new = before.keys, after.keys
    if not old or len(old) != len(new):
        return t
    if t < old[0].time:
        return min(max(0.0, t + new[0].time - old[0].time), MAX_TIME)
    for i, (key, moved) in enumerate(zip(old, new)):
        if t == key.departure:
            return moved.departure
        if t < key.departure:  # inside the key's hold
            return min(moved.time + (t - key.time), moved.departure)
        if i + 1 < len(old) and t < old[i + 1].time:
            fraction = (t - key.departure) / (old[i + 1].time - key.departure)
            return min(moved.departure + fraction * (new[i + 1].time - moved.departure),
                       new[i + 1].time)  # rounding never carries it past the next key
    return min(new[-1].departure + (t - old[-1].departure), MAX_TIME)


def moved_markers(before: Timeline, after: Timeline,
                  markers: tuple[Marker, ...]) -> tuple[Marker, ...]:
    """``markers`` of ``before`` placed on its retimed ``after`` (:func:`moved_time`)."""
    return tuple(m.moved(moved_time(before, after, m.time)) for m in markers)
