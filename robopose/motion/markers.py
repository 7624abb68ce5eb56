"""Markers: named times on an animation's time axis (``raise`` at 0.9 s, ``lower`` at 8.1 s).

A marker marks a moment for the animator (a beat, a cue, where a pick happens); it does not
change the motion. An animation holds its markers as a tuple in time order with unique,
non-empty names (:func:`ordered_markers`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from robopose.errors import ModelError
from robopose.motion.bounds import require_time


@dataclass(frozen=True)
class Marker:
    """A named time [s] on the time axis: finite, ≥ 0 and at most ``MAX_TIME``."""

    time: float
    name: str

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ModelError(f"a marker needs a name (a non-empty string), got {self.name!r}")
        if isinstance(self.time, bool):
            raise ModelError(f"marker {self.name!r}: its time must be a number of seconds, "
                             f"got {self.time!r}")
        object.__setattr__(self, "time", require_time(self.time, f"marker {self.name!r}: its time"))

    def moved(self, time: float) -> Marker:
        """The marker at ``time`` [s]."""
        return Marker(time, self.name)

    def renamed(self, name: str) -> Marker:
        return Marker(self.time, name)


def ordered_markers(markers: Iterable[Marker]) -> tuple[Marker, ...]:
    """``markers`` in time order (markers at one time by name), refused when two share a name."""
    items = tuple(markers)
    seen: set[str] = set()
    for marker in items:
        if not isinstance(marker, Marker):
            raise ModelError(f"expected a Marker, got {marker!r}")
        if marker.name in seen:
            raise ModelError(f"two markers are named {marker.name!r}; marker names are unique")
        seen.add(marker.name)
    return tuple(sorted(items, key=lambda m: (m.time, m.name)))


def marker_named(markers: Sequence[Marker], name: str) -> Marker | None:
    """The marker called ``name``, if any."""
    return next((m for m in markers if m.name == name), None)
