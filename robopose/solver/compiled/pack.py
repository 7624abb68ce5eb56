"""The arrays the compiled solver works on, made from a :class:`~robopose.solver.kernel.Kernel`
and a :class:`~robopose.solver.problem.Problem` (plain numpy: no numba needed to make them).

``kernel_arrays`` is ``(ints, geo, lim, followers, rules, reach)``: per joint ``ints`` (kind,
parent, the column of an axis-aligned revolute joint or −1, wrap kind), ``geo`` (``K``, ``D``,
``S`` of the kernel's revolute blend, or its fixed rotation three times; the origin [m]; the
axis) and ``lim`` (lower, upper, the sign of an axis-aligned axis); the followers (follower,
leader) and their rules (multiplier, offset); the reach [m].

``problem_arrays`` gives ``(layout, data)``. ``layout`` is int arrays, the ragged ones as
``starts`` / ``index`` pairs (the ``n``-th active joint's entries are
``index[starts[n]:starts[n + 1]]``): active joints, whether each turns, the targets each moves,
the term entries each turns, the active joints below each, the frames each turns. ``data``:
anchor joints and points, term vector joints and vectors, the entries' goals, weights and their
roots, each frame's entries and factors (ragged), and the angle length [m/rad].
"""

from __future__ import annotations

import numpy as np

from robopose.solver.kernel import Kernel
from robopose.solver.problem import Problem

_INT = np.int64


def _ragged(groups) -> tuple[np.ndarray, np.ndarray]:
    """``(starts, index)`` of a sequence of int sequences."""
    starts = [0]
    index: list[int] = []
    for group in groups:
        index.extend(group)
        starts.append(len(index))
    return np.array(starts, dtype=_INT), np.array(index, dtype=_INT)


def kernel_arrays(kernel: Kernel) -> tuple:
    """The kernel's constants as arrays, made once per kernel."""
    packed = kernel.packed
    if packed is not None:
        return packed
    n = kernel.n
    ints = np.empty((n, 4), dtype=_INT)
    geo = np.empty((n, 33))
    lim = np.empty((n, 3))
    for i, (k, d, s, t, u) in enumerate(kernel.consts):
        aligned = kernel.axial[i]
        column = -1 if aligned is None else aligned[0]
        ints[i] = (kernel.kind[i], kernel.parent[i], column, kernel.wrap_kind[i])
        geo[i] = (*k, *d, *s, *t, *u)
        lim[i] = (kernel.lower[i], kernel.upper[i], 1.0 if aligned is None else aligned[1])
    mimic = kernel.mimic
    followers = np.array(list(zip(mimic.followers, mimic.leaders)), dtype=_INT).reshape(-1, 2)
    rules = np.array(list(zip(mimic.multipliers, mimic.offsets)), dtype=float).reshape(-1, 2)
    kernel.packed = packed = (ints, geo, lim, followers, rules, kernel.reach)
    return packed


def _spun(problem: Problem) -> list[list[int]]:
    """Per active joint, the frames (in the order of ``problem.frames``) whose entries it turns."""
    frame_of = {i: f for f, (_, entries, _) in enumerate(problem.frames) for i in entries}
    return [list(dict.fromkeys(frame_of[i] for i in turned)) for turned in problem.turns]


def _layout(problem: Problem) -> tuple:
    active = np.array(problem.active, dtype=_INT)
    revolute = np.array(problem.revolute, dtype=_INT)
    return (active, revolute, *_ragged(problem.reaches), *_ragged(problem.turns), *_ragged(problem.below),
            *_ragged(_spun(problem)))


#: Layouts a kernel keeps arrays of.
LAYOUTS = 64


def problem_arrays(kernel: Kernel, problem: Problem) -> tuple[tuple, tuple]:
    """``(layout, data)`` of ``problem``: the layout's arrays are kept per kernel, found by the
    identity of the problem's layout tuples, which are the kernel's own (``Kernel.layouts``),
    shared by every problem of the same shape and kept as long as the kernel."""
    cache = kernel.packed_layouts
    hit = cache.get(id(problem.reaches))
    if hit is not None and hit[0] is problem.reaches:
        layout = hit[1]
    else:
        layout = _layout(problem)
        if len(cache) < LAYOUTS:
            cache[id(problem.reaches)] = (problem.reaches, layout)
    shape = kernel.shapes.get(problem.names)
    if shape is not None and shape[3] is problem.anchors:
        # plain points on effectors seen before (Problem's shape cache): only the points are new
        cached = kernel.packed_shapes.get(problem.names)
        if cached is None or cached[0] is not problem.anchors:
            cached = kernel.packed_shapes[problem.names] = (problem.anchors, _data(problem))
        data = cached[1]
        return layout, (*data[:4], np.array(problem.points, dtype=float), *data[5:10], problem.angle_length)
    return layout, _data(problem)


def _data(problem: Problem) -> tuple:
    count = problem.count
    anchor_joints = np.array([j for j, _ in problem.anchors], dtype=_INT)
    anchor_points = np.array([p for _, p in problem.anchors], dtype=float).reshape(count, 3)
    vector_joints = np.array([j for j, _ in problem.vectors], dtype=_INT)
    vectors = np.array([u for _, u in problem.vectors], dtype=float).reshape(-1, 3)
    points = np.array(problem.points, dtype=float).reshape(-1, 3)
    weights = np.array(problem.weights, dtype=float)
    roots = np.array(problem.roots, dtype=float)
    frame_starts, frame_entries = _ragged(entries for _, entries, _ in problem.frames)
    frame_factors = np.array([f for _, _, factors in problem.frames for f in factors], dtype=float)
    return (anchor_joints, anchor_points, vector_joints, vectors, points, weights, roots, frame_starts,
            frame_entries, frame_factors, problem.angle_length)
