"""A straight segment's grid samples solved all at once, each from the timeline's pose.

The same damped least squares as :func:`robopose.motion.line_track.solve_sample` with the
same null-space task (the timeline's pose at the sample's time), run on every sample side by
side in numpy: the fixed point of each is the pose :func:`solve_sample` reaches warm from the
sample before, so a segment whose samples all converge, with no joint step past the bound,
needs no sequential pass. Limits are clipped rather than taken out of the step; a sample that
does not converge here is left to the sequential pass, whose verdict is the one reported.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from robopose.motion.line_track import DAMPING, ChainJacobian
from robopose.motion.turns import Turn

MAX_BATCH_ITERATIONS = 30


class Goals(NamedTuple):
    """The goals of K samples: ``points`` (K, 3) [m], unit ``directions`` (K, 3) or world
    ``frames`` (K, 3, 3) as the chain's turn asks, else ``None``."""

    points: np.ndarray
    directions: np.ndarray | None = None
    frames: np.ndarray | None = None


def _rotation_vectors(r: np.ndarray) -> np.ndarray:
    """Rotation vectors (K, 3) of rotations (K, 3, 3) short of a half turn."""
    cos = np.clip((np.trace(r, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    skew = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(angle < 1e-6, 0.5, angle / (2.0 * np.sin(angle)))
    return scale[:, None] * skew


def _rows(chain: ChainJacobian, q: np.ndarray, goals: Goals):
    """(residuals (K, R), Jacobians (K, R, V), distances (K,) [m], angles (K,) [rad])."""
    end, moving = chain.chain_frames(q)
    r = end[:, :3, :3]
    p = r @ chain.point + end[:, :3, 3]
    axes = np.einsum("kmij,mj->kmi", moving[:, :, :3, :3], chain.local_axes)
    lever = p[:, None, :] - moving[:, :, :3, 3]
    revolute = chain.revolute[None, :, None]
    moves = np.where(revolute, np.cross(axes, lever), axes) * chain.gains[None, :, None]
    turns = np.where(revolute, axes, 0.0) * chain.gains[None, :, None]
    jp = np.zeros((len(q), len(chain.variables), 3))
    jw = np.zeros_like(jp)
    for m, col in enumerate(chain.columns):
        jp[:, col] += moves[:, m]
        jw[:, col] += turns[:, m]
    e = [goals.points - p]
    jac = [jp]
    distance = np.linalg.norm(e[0], axis=1)
    angle = np.zeros(len(q))
    scale = chain.tree.reach
    if chain.turn is Turn.DIRECTION and goals.directions is not None:
        d = r @ chain.axis
        e.append(scale * (goals.directions - d))
        jac.append(scale * np.cross(jw, d[:, None, :]))
        angle = np.arctan2(np.linalg.norm(np.cross(d, goals.directions), axis=1),
                           np.einsum("ki,ki->k", d, goals.directions))
    elif chain.turn is Turn.FRAME and goals.frames is not None:
        w = _rotation_vectors(goals.frames @ np.swapaxes(r @ chain.rotation, 1, 2))
        e.append(scale * w)
        jac.append(scale * jw)
        angle = np.linalg.norm(w, axis=1)
    return (np.concatenate(e, axis=1), np.swapaxes(np.concatenate(jac, axis=2), 1, 2),
            distance, angle)


def solve_batch(chain: ChainJacobian, reference: np.ndarray, goals: Goals, tol: float,
                angle_tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Every sample solved from its ``reference`` pose (K, N): (poses (K, N), converged (K,))."""
    tree = chain.tree
    v = chain.variables
    lower, upper = tree.lower[v], tree.upper[v]
    damping = (DAMPING * tree.reach) ** 2
    q = tree.complete(np.array(reference, dtype=float))
    target = q[:, v].copy()
    done = np.zeros(len(q), dtype=bool)
    for _ in range(MAX_BATCH_ITERATIONS):
        e, jac, distance, angle = _rows(chain, q, goals)
        done = (distance <= tol) & (angle <= angle_tol)
        if done.all():
            break
        jt = np.swapaxes(jac, 1, 2)
        a = jac @ jt + damping * np.eye(e.shape[1])
        pull = target - q[:, v]
        fix = np.linalg.solve(a, (e - np.einsum("krv,kv->kr", jac, pull))[..., None])[..., 0]
        step = np.einsum("kvr,kr->kv", jt, fix) + pull
        step[done] = 0.0
        q[:, v] = np.clip(q[:, v] + step, lower, upper)
        q = tree.complete(q)
    return q, done
