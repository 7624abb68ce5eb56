"""Distance queries of an arm against itself and its world, for one pose or many at once.

:class:`CollisionChecker` is built once per arm: it resolves the shapes, decides which pairs
count and keeps index arrays, so a query is a fixed sequence of numpy operations over all
shape pairs of all poses. A pair's distance is the smallest over its shape pairs; negative
means the shapes overlap (see :mod:`robopose.collision.geometry` for what depth means per kind).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from robopose.collision import kinds
from robopose.collision.frames import BatchKinematics
from robopose.collision.geometry import point_box_distance
from robopose.collision.pairs import PairIndex, build_pairs
from robopose.collision.shapes import LinkShapes, resolve
from robopose.collision.single import SinglePose
from robopose.model import JointTree, Pose
from robopose.model.collision_spec import CollisionSpec
from robopose.model.transforms import origin_transform

CHUNK_ELEMENTS = 250_000  # shape pairs × poses evaluated at once
# A batch this small goes pose by pose through the float path: a numpy pass costs about
# 0.6 ms whatever its size, the float path some 20 µs per pose.
FLOAT_POSES = 24


@dataclass(frozen=True)
class Contact:
    """One pair's closest approach in one pose: ``distance`` [m] < 0 means overlap by −distance."""

    first: str
    second: str
    shape_first: str
    shape_second: str
    distance: float
    point_first: tuple[float, float, float]  # [m] in the base frame
    point_second: tuple[float, float, float]

    def describe(self) -> str:
        if self.distance < 0:
            return (f"{self.shape_first} and {self.shape_second} overlap by "
                    f"{-self.distance * 1000:.1f} mm")
        return f"{self.shape_first} and {self.shape_second} {self.distance * 1000:.1f} mm apart"


def _point(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


class CollisionChecker:
    """The collision queries of one arm (``tree`` and ``spec``), built once and reused."""

    def __init__(self, tree: JointTree, spec: CollisionSpec) -> None:
        spec.check(tree)
        self.tree = tree
        self.spec = spec
        self.kinematics = BatchKinematics.of(tree)
        self.shapes: LinkShapes = resolve(tree, spec)
        self.index: PairIndex = build_pairs(tree, spec, self.shapes)
        # Floor pairs exist only when the spec has a floor, so -inf is never measured against.
        self.floor: float = spec.floor if spec.floor is not None else -math.inf
        world = [origin_transform(b.box.xyz, b.box.rpy) for b in spec.boxes]
        self.world_boxes = np.array(world).reshape(-1, 4, 4)
        self.box_half = np.concatenate(
            [self.shapes.box_half, np.array([b.box.size for b in spec.boxes]).reshape(-1, 3) / 2.0])
        names = self.index.bodies
        self._box_label = (*self.shapes.box_label, *(b.name for b in spec.boxes))
        ix = self.index
        # Shape pairs in the order _evaluate stacks them, with each one's body pair and labels.
        caps = self.shapes.capsule_label
        self._labels = (
            [(caps[i], caps[j]) for i, j, _ in ix.cc]
            + [(caps[i], self._box_label[j]) for i, j, _ in ix.cb]
            + [(caps[i], "floor") for i, _ in ix.cf]
            + [(self._box_label[i], "floor") for i, _ in ix.bf]
            + [(self._box_label[i], self._box_label[j]) for i, j, _ in ix.bb]
        )
        owner = np.concatenate([ix.cc[:, 2], ix.cb[:, 2], ix.cf[:, 1], ix.bf[:, 1], ix.bb[:, 2]])
        self._order = np.argsort(owner, kind="stable")
        sorted_owner = owner[self._order]
        self._starts = np.flatnonzero(np.diff(sorted_owner, prepend=-1))
        used = sorted_owner[self._starts]
        self.pairs: tuple[tuple[str, str], ...] = tuple(
            (names[a], names[b]) for a, b in (ix.pairs[k] for k in used))
        # Body indices of each pair: links are frame indices 0..N, world bodies come after.
        self.pair_bodies = np.array([ix.pairs[k] for k in used], dtype=int).reshape(-1, 2)
        self._r = self.shapes.capsule_radius
        # Each capsule's bounding sphere about its middle: half its length plus its radius.
        self._reach = 0.5 * np.linalg.norm(self.shapes.capsule_end - self.shapes.capsule_start,
                                           axis=-1) + self._r
        self._single = self._single_pose() if not len(self.shapes.box_link) else None
        ones = np.ones((len(self._r), 1))
        self._ends_h = np.stack([np.hstack([self.shapes.capsule_start, ones]),
                                 np.hstack([self.shapes.capsule_end, ones])], axis=-1)
        self._one = (len(tree),)  # the shape of one pose

    def _single_pose(self) -> SinglePose:
        s, ix = self.shapes, self.index
        boxes = [(tuple(float(v) for v in m[:3, :3].ravel()), tuple(float(v) for v in m[:3, 3]),
                  tuple(float(v) for v in h))
                 for m, h in zip(self.world_boxes, self.box_half)]
        return SinglePose(self.tree, zip(s.capsule_link, s.capsule_start, s.capsule_end, self._r),
                          ix.cc[:, :2], ix.cf[:, 0], ix.cb[:, :2], self.floor, boxes)

    # -- evaluation ------------------------------------------------------------------------

    def link_frames(self, q: np.ndarray) -> np.ndarray:
        """Frames (P, N+1, 4, 4) of the base and every link for poses ``q`` (P, N)."""
        return self.kinematics.link_frames(q)

    def _world_shapes(self, frames: np.ndarray):
        """Capsule ends (P, C, 3) twice and box frames (P, B, 4, 4), link boxes then world."""
        s = self.shapes
        # both ends at once, as homogeneous points: one matmul instead of two einsums (4x faster)
        ends = np.matmul(frames[:, s.capsule_link, :3, :], self._ends_h)
        a, b = ends[..., 0], ends[..., 1]
        world = np.broadcast_to(self.world_boxes, (len(frames), *self.world_boxes.shape))
        return a, b, np.concatenate([frames[:, s.box_link] @ s.box_pose, world], axis=1)

    def _evaluate(self, frames: np.ndarray, points: bool):
        """Signed distance of every shape pair (P, S), and their points if ``points``."""
        ix, r, half = self.index, self._r, self.box_half
        a, b, boxes = self._world_shapes(frames)
        parts = []
        if len(ix.cc):
            i, j = ix.cc[:, 0], ix.cc[:, 1]
            parts.append(kinds.capsules(a[:, i], b[:, i], r[i], a[:, j], b[:, j], r[j], points))
        if len(ix.cb):
            i, j = ix.cb[:, 0], ix.cb[:, 1]
            parts.append(kinds.capsule_box(a[:, i], b[:, i], r[i], boxes[:, j], half[j], points))
        if len(ix.cf):
            i = ix.cf[:, 0]
            parts.append(kinds.capsule_floor(a[:, i], b[:, i], r[i], self.floor, points))
        if len(ix.bf):
            i = ix.bf[:, 0]
            parts.append(kinds.box_floor(boxes[:, i], half[i], self.floor, points))
        if len(ix.bb):
            i, j = ix.bb[:, 0], ix.bb[:, 1]
            parts.append(kinds.boxes(boxes[:, i], half[i], boxes[:, j], half[j], points))
        if not parts:
            empty = np.zeros((len(frames), 0))
            return empty, np.zeros((len(frames), 0, 3)), np.zeros((len(frames), 0, 3))
        dist = np.concatenate([p[0] for p in parts], axis=1)
        if not points:
            return dist, None, None
        return (dist, np.concatenate([p[1] for p in parts], axis=1),
                np.concatenate([p[2] for p in parts], axis=1))

    def _least(self, frames: np.ndarray) -> np.ndarray:
        """The smallest signed distance over all pairs for each pose, (P,).

        Capsule pairs are culled first: a pair whose bounding-sphere bound is above the least
        upper bound of its pose (the distance between two points of the shapes) cannot be the
        closest, so the exact distance is computed only for the (pose, pair) entries left.
        """
        ix, r, half = self.index, self._r, self.box_half
        a, b, boxes = self._world_shapes(frames)
        best = np.full(len(frames), np.inf)
        exact = []
        if len(ix.cf):
            i = ix.cf[:, 0]
            exact.append(kinds.capsule_floor(a[:, i], b[:, i], r[i], self.floor, False)[0])
        if len(ix.bf):
            i = ix.bf[:, 0]
            exact.append(kinds.box_floor(boxes[:, i], half[i], self.floor, False)[0])
        if len(ix.bb):
            i, j = ix.bb[:, 0], ix.bb[:, 1]
            exact.append(kinds.boxes(boxes[:, i], half[i], boxes[:, j], half[j], False)[0])
        for d in exact:
            best = np.minimum(best, d.min(axis=1))
        middle = 0.5 * (a + b)
        bounds: list[tuple[Callable[..., Any], np.ndarray, np.ndarray, np.ndarray]] = []
        if len(ix.cc):
            i, j = ix.cc[:, 0], ix.cc[:, 1]
            gap = self._middle_gaps(middle)
            bounds.append((kinds.capsules, gap - self._reach[i] - self._reach[j], i, j))
            best = np.minimum(best, (gap - r[i] - r[j]).min(axis=1))
        if len(ix.cb):
            i, j = ix.cb[:, 0], ix.cb[:, 1]
            centre = self._middle_box_distances(middle, boxes)
            bounds.append((kinds.capsule_box, centre - self._reach[i], i, j))
            best = np.minimum(best, (centre - r[i]).min(axis=1))
        for kind, lower, i, j in bounds:
            pose, k = np.nonzero(lower <= best[:, None])
            if not len(pose):
                continue
            ci, other = i[k], j[k]
            if kind is kinds.capsules:
                d = kinds.capsules(a[pose, ci], b[pose, ci], r[ci], a[pose, other], b[pose, other],
                                   r[other], False)[0]
            else:
                d = kinds.capsule_box(a[pose, ci], b[pose, ci], r[ci], boxes[pose, other],
                                      half[other], False)[0]
            np.minimum.at(best, pose, d)
        return best

    def _batch(self, q) -> tuple[np.ndarray, bool]:
        if isinstance(q, Pose):
            q = self.tree.check_pose(q)
        q = np.asarray(q, dtype=float)
        single = q.ndim == 1
        return (q[None] if single else q), single

    def _middle_gaps(self, middle: np.ndarray) -> np.ndarray:
        """The distance [m] between the middles of the two capsules of each capsule pair, (P, C)."""
        i, j = self.index.cc[:, 0], self.index.cc[:, 1]
        return np.linalg.norm(middle[:, i] - middle[:, j], axis=-1)

    def _middle_box_distances(self, middle: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        """The box's signed distance [m] at the capsule's middle for each capsule–box pair,
        (P, B). It is 1-Lipschitz, so no point of the capsule is deeper than this less the
        capsule's reach."""
        i, j = self.index.cb[:, 0], self.index.cb[:, 1]
        box = boxes[:, j]
        local = np.einsum("pkji,pkj->pki", box[..., :3, :3], middle[:, i] - box[..., :3, 3])
        return point_box_distance(local, self.box_half[j])

    def _lower_bounds(self, frames: np.ndarray) -> np.ndarray:
        """A lower bound of every shape pair's signed distance (P, S), in ``_evaluate``'s
        order: bounding spheres for capsule pairs, the box's distance at a capsule's middle
        less its reach for capsule–box pairs, exact for the rest (cheap already)."""
        ix, r, half, reach = self.index, self._r, self.box_half, self._reach
        a, b, boxes = self._world_shapes(frames)
        middle = 0.5 * (a + b)
        parts = []
        if len(ix.cc):
            i, j = ix.cc[:, 0], ix.cc[:, 1]
            parts.append(self._middle_gaps(middle) - reach[i] - reach[j])
        if len(ix.cb):
            parts.append(self._middle_box_distances(middle, boxes) - reach[ix.cb[:, 0]])
        if len(ix.cf):
            i = ix.cf[:, 0]
            parts.append(kinds.capsule_floor(a[:, i], b[:, i], r[i], self.floor, False)[0])
        if len(ix.bf):
            i = ix.bf[:, 0]
            parts.append(kinds.box_floor(boxes[:, i], half[i], self.floor, False)[0])
        if len(ix.bb):
            i, j = ix.bb[:, 0], ix.bb[:, 1]
            parts.append(kinds.boxes(boxes[:, i], half[i], boxes[:, j], half[j], False)[0])
        return np.concatenate(parts, axis=1) if parts else np.zeros((len(frames), 0))

    def pair_lower_bounds(self, q) -> np.ndarray:
        """A lower bound [m] of each pair's signed distance in :attr:`pairs`, (P, M) or (M,):
        exact for floor and box–box pairs, from bounding spheres otherwise; a few times
        cheaper than :meth:`pair_distances`, for ruling pairs out before computing them."""
        q, single = self._batch(q)
        if not self.pairs:
            return np.zeros(0) if single else np.zeros((len(q), 0))
        per_pair = self._distances(
            q, lambda d: np.minimum.reduceat(d[:, self._order], self._starts, axis=1),
            self._lower_bounds)
        return per_pair[0] if single else per_pair

    def pair_distances_at(self, q, pose, pair) -> np.ndarray:
        """Exact signed distance [m] of pair ``pair[k]`` (an index into :attr:`pairs`) in pose
        ``q[pose[k]]``, shape (K,): :meth:`pair_distances` for just those entries."""
        q = np.asarray(q, dtype=float).reshape(-1, len(self.tree))
        pose, pair = np.asarray(pose, dtype=int), np.asarray(pair, dtype=int)
        if not len(pair):
            return np.zeros(0)
        sizes = np.diff(np.append(self._starts, len(self._order)))
        counts = sizes[pair]
        first = np.cumsum(counts) - counts
        entry = np.repeat(np.arange(len(pair)), counts)
        column = self._order[self._starts[pair][entry] + np.arange(len(entry)) - first[entry]]
        used, row = np.unique(pose[entry], return_inverse=True)
        a, b, boxes = self._world_shapes(self.link_frames(q[used]))
        ix, r, half = self.index, self._r, self.box_half
        d = np.empty(len(entry))
        offset = 0
        for kind, table in (("cc", ix.cc), ("cb", ix.cb), ("cf", ix.cf), ("bf", ix.bf),
                            ("bb", ix.bb)):
            sel = np.flatnonzero((column >= offset) & (column < offset + len(table)))
            if len(sel):
                k, p = column[sel] - offset, row[sel]
                i = table[k, 0]
                j = table[k, 1] if kind in ("cc", "cb", "bb") else None
                if kind == "cc":
                    d[sel] = kinds.capsules(a[p, i], b[p, i], r[i], a[p, j], b[p, j], r[j], False)[0]
                elif kind == "cb":
                    d[sel] = kinds.capsule_box(a[p, i], b[p, i], r[i], boxes[p, j], half[j], False)[0]
                elif kind == "cf":
                    d[sel] = kinds.capsule_floor(a[p, i], b[p, i], r[i], self.floor, False)[0]
                elif kind == "bf":
                    d[sel] = kinds.box_floor(boxes[p, i], half[i], self.floor, False)[0]
                else:
                    d[sel] = kinds.boxes(boxes[p, i], half[i], boxes[p, j], half[j], False)[0]
            offset += len(table)
        return np.minimum.reduceat(d, first)

    def _distances(self, q: np.ndarray, reduce, evaluate=None) -> np.ndarray:
        """``reduce(dist)`` of every shape pair's distance for poses ``q`` (P, N) (or of
        ``evaluate(frames)`` instead), computed in chunks so the temporaries of a long motion
        stay within a few tens of MB."""
        evaluate = evaluate or (lambda frames: self._evaluate(frames, points=False)[0])
        chunk = max(1, CHUNK_ELEMENTS // max(len(self._labels), 1))
        parts = [reduce(evaluate(self.link_frames(q[k:k + chunk])))
                 for k in range(0, len(q), chunk)]
        return np.concatenate(parts) if parts else reduce(np.zeros((0, len(self._labels))))

    def shape_distances(self, q) -> np.ndarray:
        """Signed distance [m] of every shape pair, shape (P, S) (or (S,) for one pose)."""
        q, single = self._batch(q)
        dist = self._distances(q, lambda d: d)
        return dist[0] if single else dist

    def pair_distances(self, q) -> np.ndarray:
        """Signed distance [m] of every pair in :attr:`pairs`, shape (P, M) or (M,)."""
        q, single = self._batch(q)
        if not self.pairs:
            return np.zeros(0) if single else np.zeros((len(q), 0))
        per_pair = self._distances(
            q, lambda d: np.minimum.reduceat(d[:, self._order], self._starts, axis=1))
        return per_pair[0] if single else per_pair

    def clearance(self, q) -> np.ndarray | float:
        """The smallest signed distance [m] over all pairs: a float, or (P,) for many poses
        (+inf where no pair counts)."""
        if self._single is not None and type(q) is np.ndarray and q.shape == self._one:
            return self._single.clearance(q)  # the per-frame case, without _batch's copies
        q, single = self._batch(q)
        if self._single is not None and len(q) <= FLOAT_POSES:
            least = np.array([self._single.clearance(row) for row in q], dtype=float)
            return float(least[0]) if single else least
        chunk = max(1, CHUNK_ELEMENTS // max(len(self._labels), 1))
        parts = [self._least(self.link_frames(q[k:k + chunk])) for k in range(0, len(q), chunk)]
        least = np.concatenate(parts) if parts else np.zeros(0)
        return float(least[0]) if single else least

    def collides(self, q, margin: float = 0.0):
        """True where some pair is closer than ``margin`` [m] (0: touching or overlapping)."""
        if self._single is not None and type(q) is np.ndarray and q.shape == self._one:
            return self._single.clearance(q, stop_below=margin, ignore_above=margin) <= margin
        batch, single = self._batch(q)
        if single and self._single is not None:
            return self._single.clearance(batch[0], stop_below=margin, ignore_above=margin) <= margin
        least = self.clearance(batch)
        return least <= margin

    def contacts(self, q: Pose | np.ndarray, margin: float | None = None) -> list[Contact]:
        """Each pair's closest approach in one pose, nearest first; only those within
        ``margin`` [m] when given (``margin=0``: the pairs that touch or overlap)."""
        q, _ = self._batch(q)
        dist, pa, pb = self._evaluate(self.link_frames(q[:1]), points=True)
        dist, pa, pb = dist[0], pa[0], pb[0]
        out = []
        for k, start in enumerate(self._starts):
            stop = self._starts[k + 1] if k + 1 < len(self._starts) else len(self._order)
            group = self._order[start:stop]
            best = int(group[np.argmin(dist[group])])
            if margin is not None and dist[best] > margin:
                continue
            (first, second), (shape_first, shape_second) = self.pairs[k], self._labels[best]
            out.append(Contact(first, second, shape_first, shape_second, float(dist[best]),
                               _point(pa[best]), _point(pb[best])))
        return sorted(out, key=lambda c: c.distance)

