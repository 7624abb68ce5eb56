"""Which pairs of bodies count, and the shape pairs each one expands into, as index arrays.

Bodies are the links (frame 0 is the base link, 1..N the joints' links) followed by the world
bodies (the floor, if any, then the keep-out boxes). A link pair counts unless the links are
adjacent (one is the other's parent) or the pair is allowed; every link but the base counts
against every world body unless allowed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robopose.collision.shapes import LinkShapes
from robopose.model import JointTree
from robopose.model.collision_spec import CollisionSpec


@dataclass(frozen=True)
class PairIndex:
    """Shape pairs grouped by kind; every ``*_pair`` array holds the body pair's index.

    Capsule indices refer to :class:`LinkShapes` capsules, box indices to the link boxes
    followed by the world boxes.
    """

    bodies: tuple[str, ...]
    pairs: tuple[tuple[int, int], ...]  # body indices, first < second
    cc: np.ndarray  # (K, 3): capsule, capsule, pair
    cb: np.ndarray  # (K, 3): capsule, box, pair
    cf: np.ndarray  # (K, 2): capsule, pair
    bf: np.ndarray  # (K, 2): box, pair
    bb: np.ndarray  # (K, 3): box, box, pair


def build_pairs(tree: JointTree, spec: CollisionSpec, shapes: LinkShapes) -> PairIndex:
    links = spec.link_names(tree)
    world = spec.world_names()
    bodies = (*links, *world)
    allowed = {p.key for p in spec.allowed}
    n_links, n_link_boxes = len(links), len(shapes.box_link)
    caps_of: list[list[int]] = [np.flatnonzero(shapes.capsule_link == i).tolist() for i in range(n_links)]
    boxes_of: list[list[int]] = [np.flatnonzero(shapes.box_link == i).tolist() for i in range(n_links)]
    floor = spec.floor is not None
    world_box = {b.name: n_link_boxes + k for k, b in enumerate(spec.boxes)}
    parent = [-1, *(int(p) + 1 for p in tree.parent_indices)]  # frame index of each link's parent
    pairs: list[tuple[int, int]] = []
    # Rows of (shape, shape or body, pair) indices, as plain ints or numpy integers.
    cc: list[tuple[int, ...]] = []
    cb: list[tuple[int, ...]] = []
    cf: list[tuple[int, ...]] = []
    bf: list[tuple[int, ...]] = []
    bb: list[tuple[int, ...]] = []

    def add(first: int, second: int) -> int | None:
        if frozenset((bodies[first], bodies[second])) in allowed:
            return None
        pairs.append((first, second))
        return len(pairs) - 1

    for a in range(n_links):
        for b in range(a + 1, n_links):
            if parent[b] == a or parent[a] == b or not (len(caps_of[a]) + len(boxes_of[a])) or not (
                    len(caps_of[b]) + len(boxes_of[b])):
                continue
            k = add(a, b)
            if k is None:
                continue
            cc += [(i, j, k) for i in caps_of[a] for j in caps_of[b]]
            cb += [(i, j, k) for i in caps_of[a] for j in boxes_of[b]]
            cb += [(i, j, k) for i in caps_of[b] for j in boxes_of[a]]
            bb += [(i, j, k) for i in boxes_of[a] for j in boxes_of[b]]
    for offset, name in enumerate(world):
        w = n_links + offset
        for a in range(1, n_links):
            if not (len(caps_of[a]) + len(boxes_of[a])):
                continue
            k = add(a, w)
            if k is None:
                continue
            if floor and offset == 0:
                cf += [(i, k) for i in caps_of[a]]
                bf += [(i, k) for i in boxes_of[a]]
            else:
                cb += [(i, world_box[name], k) for i in caps_of[a]]
                bb += [(i, world_box[name], k) for i in boxes_of[a]]

    def array(rows: list, width: int) -> np.ndarray:
        return np.array(rows, dtype=int).reshape(-1, width)

    return PairIndex(bodies, tuple(pairs), array(cc, 3), array(cb, 3), array(cf, 2),
                     array(bf, 2), array(bb, 3))
