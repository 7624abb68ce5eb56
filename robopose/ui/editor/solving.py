"""The editor's calls to the solver: the document's targets, kept clear of collisions.

No pygame. With avoidance on (:attr:`EditorState.avoid`, and the arm has collision geometry)
no solved pose comes closer than :data:`~robopose.ui.editor.collisions.AVOID_MARGIN` to a collision
while the pose on screen keeps that margin.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from robopose.solver import IKResult, SolveOptions, solve
from robopose.ui.document import Document
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.editor.collisions import avoidance_for
from robopose.ui.state import UNREACHABLE, EditorState

LIVE_ITERATIONS = 30  # solver budget per mouse move while a target is dragged


def _residuals(tree, pose, doc: Document) -> dict[str, float]:
    """Each target's distance [m] from its effector at ``pose``."""
    effectors = arm_geometry(tree, pose).effectors
    return {t.effector: float(np.linalg.norm(effectors[tree.effector_index(t.effector)]
                                             - np.asarray(t.position))) for t in doc.targets}


def solve_targets(state: EditorState, live: bool) -> tuple[IKResult, tuple[str, ...]]:
    """The solver's answer for the document's targets and the targets it left short only to
    stay clear of a collision. With avoidance on (``state.avoid`` and collision geometry) no
    pose closer than :data:`~robopose.ui.editor.collisions.AVOID_MARGIN` is taken when the current
    pose keeps it: the quick live solve's CCD sweeps may cross a shape, so it falls back to the
    full solve with restarts, and then to the current pose."""
    doc, tree = state.doc, state.tree
    budget = SolveOptions(iterations_per_attempt=LIVE_ITERATIONS, restarts=0) if live else SolveOptions()
    avoid = avoidance_for(doc.arm) if state.avoid else None
    result = solve(tree, doc.pose, doc.target_points, replace(budget, avoid_collisions=avoid),
                   weights=doc.target_weights)
    if avoid is None:
        return result, ()
    if not avoid.clear(result.pose.q) and avoid.clear(doc.pose.q):
        if live:
            result = solve(tree, doc.pose, doc.target_points, SolveOptions(avoid_collisions=avoid),
                           weights=doc.target_weights)
        if not avoid.clear(result.pose.q):
            result = result._replace(pose=doc.pose, errors=_residuals(tree, doc.pose, doc),
                                     converged=False, clearance=avoid.clearance(doc.pose.q))
    limit = UNREACHABLE * max(tree.reach, 1e-6)
    short = [n for n, e in result.errors.items() if e > limit]
    if not short:
        return result, ()
    free = solve(tree, result.pose, doc.target_points, budget, weights=doc.target_weights)
    return result, tuple(sorted(n for n in short if free.errors.get(n, math.inf) <= limit))
