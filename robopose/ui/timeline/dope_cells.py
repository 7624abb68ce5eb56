"""Key cells as the dope sheet edits them: one joint's value in one key frame.

A key frame is a time, a (partial) pose, an interpolation and a hold; the dope sheet shows it
as one cell on each row of a joint it sets. These functions move, delete, copy and paste cells
and return a new :class:`~robopose.motion.Timeline` with the selection's cells after the edit.
A key frame whose every cell moves moves whole (it keeps its library pose name, interpolation
and hold); cells moved out of a key frame leave it inline and form a key at the new time, or join
the key frame already there (their values win). Pure: no pygame, and an edit the timeline
refuses (keys overlapping a hold) raises :class:`~robopose.errors.ModelError`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from robopose.motion import Interpolation, Keyframe, PartialPose, TangentMap, Timeline
from robopose.motion.tangents import NO_TANGENTS
from robopose.ui.timeline.dope_state import Cell, CopiedKey

SAME_TIME = 1e-6  # [s] keys closer than this are one key frame


@dataclass(frozen=True)
class _Piece:
    """Values landing at one time: from a whole key frame (``key`` set) or loose cells."""

    time: float
    values: dict[str, float]
    key: Keyframe | None = None
    interpolation: Interpolation = Interpolation.SMOOTH
    hold: float = 0.0
    moved: bool = True
    tangents: TangentMap = NO_TANGENTS


class KeyTable(NamedTuple):
    """A timeline's keys as arrays, for drawing and hit tests: ``times`` (K,) [s], ``mask``
    (K, N) whether key k sets joint n (tree order), ``values`` (K, N) [rad or m] (0 where
    unset)."""

    times: np.ndarray
    mask: np.ndarray
    values: np.ndarray


_tables: list[tuple[Timeline, KeyTable]] = []  # the last few timelines seen (they are immutable)


def key_table(timeline: Timeline) -> KeyTable:
    """``timeline``'s :class:`KeyTable`, built once per timeline (a redraw reuses it)."""
    for seen, table in _tables:
        if seen is timeline:
            return table
    names = timeline.tree.names
    column = {n: k for k, n in enumerate(names)}
    count = len(timeline)
    mask = np.zeros((count, len(names)), dtype=bool)
    values = np.zeros((count, len(names)))
    for i in range(count):
        pose = timeline.resolved(i)
        for n, v in zip(pose.names, pose.as_dict().values()):
            mask[i, column[n]] = True
            values[i, column[n]] = v
    times = np.array([k.time for k in timeline.keys], dtype=float)
    table = KeyTable(times, mask, values)
    _tables[:] = [(timeline, table), *_tables[:3]]
    return table


def cells_of(timeline: Timeline) -> list[Cell]:
    """Every cell of ``timeline``, key by key in tree order."""
    return [(i, n) for i in range(len(timeline)) for n in timeline.resolved(i).names]


def key_cells(timeline: Timeline, index: int) -> frozenset[Cell]:
    return frozenset((index, n) for n in timeline.resolved(index).names)


def value_of(timeline: Timeline, cell: Cell) -> float:
    return timeline.resolved(cell[0])[cell[1]]


def _assemble(timeline: Timeline, pieces: Iterable[_Piece]) -> tuple[Timeline, frozenset[Cell]]:
    """A timeline from ``pieces`` (merged where they share a time, moved values winning) and
    the cells of the moved pieces in it."""
    groups: list[list[_Piece]] = []
    for piece in sorted(pieces, key=lambda p: (p.time, p.moved)):
        if groups and abs(groups[-1][0].time - piece.time) < SAME_TIME:
            groups[-1].append(piece)
        else:
            groups.append([piece])
    keys: list[Keyframe] = []
    moved_at: list[tuple[int, set[str]]] = []
    for group in groups:
        t = group[0].time
        moved = {n for p in group if p.moved for n in p.values}
        whole = [p for p in group if p.key is not None]
        if len(group) == 1 and whole:
            key = whole[0].key
            assert key is not None
            key = key if key.time == t else replace(key, time=t)
        else:
            values: dict[str, float] = {}
            tangents: dict = {}
            for p in group:  # stationary first (sorted), so moved values win
                values.update(p.values)
                tangents.update(p.tangents if p.key is None else p.key.tangents)
            lead = next((p for p in reversed(group) if p.moved), group[0])
            key = Keyframe(t, PartialPose(timeline.tree, values), lead.interpolation, lead.hold,
                           TangentMap(tangents).only(values))
        keys.append(key)
        if moved:
            moved_at.append((len(keys) - 1, moved))
    out = Timeline(timeline.tree, keys, timeline.library)
    return out, frozenset((i, n) for i, names in moved_at for n in names)


def _pieces(timeline: Timeline, cells: frozenset[Cell], dt: float,
            values: dict[Cell, float] | None = None) -> list[_Piece]:
    """Every key frame cut into what stays and what moves by ``dt`` [s]."""
    out = []
    for i, key in enumerate(timeline.keys):
        pose = timeline.resolved(i)
        mine = {n for n in pose.names if (i, n) in cells}
        new = {n: (values or {}).get((i, n), pose[n]) for n in mine}
        if mine and len(mine) == len(pose) and new == {n: pose[n] for n in mine}:
            out.append(_Piece(max(0.0, key.time + dt), new, key, key.interpolation, key.hold))
            continue
        if not mine:  # untouched: the key frame as it is
            out.append(_Piece(key.time, pose.as_dict(), key, key.interpolation, key.hold,
                              moved=False))
            continue
        stay = {n: pose[n] for n in pose.names if n not in mine}
        if stay:
            out.append(_Piece(key.time, stay, None, key.interpolation, key.hold, moved=False,
                              tangents=key.tangents.only(stay)))
        if mine:
            out.append(_Piece(max(0.0, key.time + dt), new, None, key.interpolation,
                              key.hold if not stay else 0.0, tangents=key.tangents.only(mine)))
    return out


def move_cells(timeline: Timeline, cells: frozenset[Cell], dt: float,
               values: dict[Cell, float] | None = None) -> tuple[Timeline, frozenset[Cell]]:
    """``cells`` moved by ``dt`` [s] (their ``values`` replaced where given) and where they
    are now."""
    if not cells:
        return timeline, cells
    return _assemble(timeline, _pieces(timeline, cells, dt, values))


def delete_cells(timeline: Timeline, cells: frozenset[Cell]) -> Timeline:
    """``timeline`` without ``cells``; a key frame left without cells goes."""
    keys = []
    for i, key in enumerate(timeline.keys):
        pose = timeline.resolved(i)
        keep = {n: pose[n] for n in pose.names if (i, n) not in cells}
        if len(keep) == len(pose):
            keys.append(key)
        elif keep:
            keys.append(replace(key, pose=PartialPose(timeline.tree, keep),
                                tangents=key.tangents.only(keep)))
    return Timeline(timeline.tree, keys, timeline.library)


def copy_cells(timeline: Timeline, cells: frozenset[Cell]) -> tuple[CopiedKey, ...]:
    """``cells`` as copied keys, timed from the earliest of them."""
    if not cells:
        return ()
    t0 = min(timeline[i].time for i, _ in cells)
    order = {n: k for k, n in enumerate(timeline.tree.names)}
    return tuple(CopiedKey(timeline[i].time - t0, n, value_of(timeline, (i, n)),
                           timeline[i].interpolation, timeline[i].hold)
                 for i, n in sorted(cells, key=lambda c: (c[0], order[c[1]])))


def paste_cells(timeline: Timeline, copied: tuple[CopiedKey, ...],
                at: float) -> tuple[Timeline, frozenset[Cell]]:
    """``copied`` keys placed from ``at`` [s] (joining key frames already at those times, their
    values winning) and the pasted cells."""
    pieces = _pieces(timeline, frozenset(), 0.0)
    pieces = [replace(p, moved=False) for p in pieces]
    by_time: dict[float, list[CopiedKey]] = {}
    for c in copied:
        by_time.setdefault(round(at + c.offset, 9), []).append(c)
    for t, group in by_time.items():
        pieces.append(_Piece(max(0.0, t), {c.joint: c.value for c in group}, None,
                             group[0].interpolation, group[0].hold))
    return _assemble(timeline, pieces)


def key_indices(cells: Iterable[Cell]) -> tuple[int, ...]:
    """The key frames that ``cells`` lie in, in order."""
    return tuple(sorted({i for i, _ in cells}))
