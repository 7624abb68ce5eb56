"""Key tangents: the slope a smooth curve has where it meets a key, per joint.

A smooth segment (:attr:`~robopose.motion.interpolation.Interpolation.SMOOTH`) is a cubic
Hermite curve, fixed by its two end values and its two end slopes [unit/s]. By default each
slope is the monotone (PCHIP) slope of the knot, which cannot overshoot; a key may replace it,
per joint, with one of Blender's handle types:

* ``AUTO_CLAMPED`` — the default: the monotone slope. Never stored; a key whose joint has no
  tangent entry is auto-clamped;
* ``VECTOR`` — the in slope points at the previous key that sets the joint, the out slope at
  the next one (each side's secant): between two vector keys the curve is a straight line;
* ``ALIGNED`` — one slope for both sides, so the curve is C1 at the key (in value/time a
  Hermite handle has no length of its own: aligned handles are equal slopes);
* ``FREE`` — the in slope and the out slope are independent (a corner at the key).

The in slope shapes the end of the segment arriving at the key, the out slope the start of the
segment leaving it (after the key's hold). A side whose segment is not smooth (linear, step,
ease) ignores the key's tangent; the tangent is kept, so switching that segment back to smooth
brings it back. A free or aligned slope may make a segment overshoot its keys (even past a
joint limit): the pre-flight check finds that in its samples.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum

from robopose.errors import ModelError


class TangentMode(str, Enum):
    """How a key's slopes for one joint are chosen (Blender's handle types of the same name)."""

    AUTO_CLAMPED = "auto_clamped"  # the monotone slope; cannot overshoot (the default)
    FREE = "free"  # in and out slopes given, independent
    ALIGNED = "aligned"  # one slope given, the same on both sides (C1 at the key)
    VECTOR = "vector"  # each side points at its neighbouring key (its secant)


def as_mode(mode: TangentMode | str) -> TangentMode:
    """``mode`` as a TangentMode; an unknown name is a ModelError listing the modes."""
    try:
        return TangentMode(mode)
    except ValueError:
        known = ", ".join(m.value for m in TangentMode)
        raise ModelError(f"unknown tangent mode {mode!r}; modes: {known}") from None


def _slope(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ModelError(f"{what} must be a finite number [unit/s], got {value!r}")
    return float(value)


@dataclass(frozen=True)
class Tangent:
    """One joint's tangent at one key: its ``mode`` and, for ``FREE`` and ``ALIGNED``, the
    slopes [unit/s] the curve has arriving at the key (``in_slope``) and leaving it
    (``out_slope``). ``AUTO_CLAMPED`` and ``VECTOR`` have no stored slopes (None): they
    follow from the neighbouring keys. An ``ALIGNED`` tangent given one slope uses it on
    both sides; given two, they must be equal."""

    mode: TangentMode
    in_slope: float | None = None
    out_slope: float | None = None

    def __post_init__(self) -> None:
        mode = as_mode(self.mode)
        object.__setattr__(self, "mode", mode)
        given = [s for s in (self.in_slope, self.out_slope) if s is not None]
        if mode in (TangentMode.AUTO_CLAMPED, TangentMode.VECTOR):
            if given:
                raise ModelError(f"a {mode.value} tangent takes no slopes; its slopes follow from "
                                 f"the neighbouring keys")
            return
        if mode is TangentMode.FREE:
            if len(given) != 2:
                raise ModelError("a free tangent needs both an in slope and an out slope")
            object.__setattr__(self, "in_slope", _slope(self.in_slope, "the in slope"))
            object.__setattr__(self, "out_slope", _slope(self.out_slope, "the out slope"))
            return
        if not given:
            raise ModelError("an aligned tangent needs a slope")
        slopes = [_slope(s, "an aligned slope") for s in given]
        if slopes[0] != slopes[-1]:
            raise ModelError(f"an aligned tangent has one slope on both sides, got in "
                             f"{slopes[0]:g} and out {slopes[-1]:g}")
        object.__setattr__(self, "in_slope", slopes[0])
        object.__setattr__(self, "out_slope", slopes[0])

    @classmethod
    def free(cls, in_slope: float, out_slope: float) -> Tangent:
        return cls(TangentMode.FREE, in_slope, out_slope)

    @classmethod
    def aligned(cls, slope: float) -> Tangent:
        return cls(TangentMode.ALIGNED, slope, slope)

    @classmethod
    def vector(cls) -> Tangent:
        return cls(TangentMode.VECTOR)

    @property
    def stored(self) -> bool:
        """True unless auto-clamped (the default, which is never stored)."""
        return self.mode is not TangentMode.AUTO_CLAMPED

    def scaled(self, in_factor: float, out_factor: float) -> Tangent:
        """The slopes multiplied by ``in_factor`` / ``out_factor`` (a segment stretched by k
        keeps its shape with its end slope times 1/k). An aligned tangent takes the smaller
        factor on both sides, so it stays aligned."""
        if self.mode is TangentMode.FREE:
            assert self.in_slope is not None and self.out_slope is not None
            return Tangent.free(self.in_slope * in_factor, self.out_slope * out_factor)
        if self.mode is TangentMode.ALIGNED:
            assert self.in_slope is not None
            return Tangent.aligned(self.in_slope * min(in_factor, out_factor))
        return self


class TangentMap(Mapping[str, Tangent]):
    """A key's tangents by joint name: immutable, hashable, equal by content.

    Only stored tangents are kept: an ``AUTO_CLAMPED`` entry is dropped, so an empty map is a
    key whose every joint is auto-clamped."""

    __slots__ = ("_items", "_lookup")

    def __init__(self, items: Mapping[str, Tangent] | Iterable[tuple[str, Tangent]] = ()) -> None:
        pairs = items.items() if isinstance(items, Mapping) else items
        lookup: dict[str, Tangent] = {}
        for joint, tangent in pairs:
            if not isinstance(joint, str) or not isinstance(tangent, Tangent):
                raise ModelError(f"a key's tangents map joint names to Tangent values, got "
                                 f"{joint!r}: {tangent!r}")
            if tangent.stored:
                lookup[joint] = tangent
        self._lookup = lookup
        self._items = tuple(sorted(lookup.items()))

    def __getitem__(self, joint: str) -> Tangent:
        return self._lookup[joint]

    def __iter__(self) -> Iterator[str]:
        return (joint for joint, _ in self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, TangentMap):
            return self._items == other._items
        if isinstance(other, Mapping):
            return self._lookup == dict(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self._items)

    def __repr__(self) -> str:
        return f"TangentMap({dict(self._items)!r})"

    def mode(self, joint: str) -> TangentMode:
        """The joint's mode (``AUTO_CLAMPED`` when the map has no entry for it)."""
        tangent = self._lookup.get(joint)
        return TangentMode.AUTO_CLAMPED if tangent is None else tangent.mode

    def with_tangent(self, joint: str, tangent: Tangent) -> TangentMap:
        """This map with ``joint`` set to ``tangent`` (auto-clamped removes the entry)."""
        return TangentMap({**self._lookup, joint: tangent})

    def only(self, joints: Iterable[str]) -> TangentMap:
        """The entries of these joints only."""
        keep = set(joints)
        return TangentMap((j, t) for j, t in self._items if j in keep)


NO_TANGENTS = TangentMap()


def stretch_factors(times: Sequence[float], departures: Sequence[float], sets: Sequence[bool],
                    new_times: Sequence[float], new_departures: Sequence[float],
                    index: int) -> tuple[float, float]:
    """How much the motion arriving at key ``index`` and the motion leaving it were sped up
    (old duration / new duration) between two timings of the same keys, for a joint that the
    keys with ``sets`` True set; 1 for a side with no motion. Multiplying a slope by its
    side's factor keeps the segment's shape when its duration changes."""
    before = [i for i in range(index) if sets[i]]
    after = [i for i in range(index + 1, len(sets)) if sets[i]]
    factor_in = factor_out = 1.0
    if before:
        p = before[-1]
        factor_in = (times[index] - departures[p]) / (new_times[index] - new_departures[p])
    if after:
        n = after[0]
        factor_out = (times[n] - departures[index]) / (new_times[n] - new_departures[index])
    return factor_in, factor_out
