"""Where the restarts of :func:`~robopose.solver.batch.solve_many` start, for many problems at once.

The kinds are those of :mod:`robopose.solver.attempts` (half-turned, near the best pose,
random), drawn with numpy from one seeded generator, so a batch solve is deterministic.
"""

from __future__ import annotations

import math

import numpy as np

from robopose.solver.attempts import NEAR_SPREAD
from robopose.solver.batch_frames import Arr
from robopose.solver.kernel import FIXED, REVOLUTE, Kernel


class Seeds:
    """Restart poses for ``kernel``'s tree; ``active`` are the joints the problems move. Every
    seed keeps the joints no target depends on as the best pose so far has them, which are the
    start's (mirrors ``solve``: :func:`~robopose.solver.attempts.idle_joints`)."""

    def __init__(self, kernel: Kernel, active: tuple[int, ...], seed: int) -> None:
        self.kernel = kernel
        moving = set(active)
        self.idle = [j for j in range(kernel.n)
                     if kernel.kind[j] != FIXED and kernel.independent[j] and j not in moving]
        self.rng = np.random.default_rng(seed)
        # mirrors attempts.flip_joint: the first active revolute joint with room for half a turn
        self.flip = next((j for j in active if kernel.kind[j] == REVOLUTE
                          and kernel.upper[j] - kernel.lower[j] >= math.pi), None)
        lo, hi = np.array(kernel.lower), np.array(kernel.upper)
        # mirrors attempts.random_pose: continuous joints draw from one turn
        lo2, hi2 = np.maximum(lo, -math.pi), np.minimum(hi, math.pi)
        beyond = lo2 > hi2
        lo2[beyond], hi2[beyond] = lo[beyond], np.minimum(hi[beyond], lo[beyond] + 2 * math.pi)
        self.lower, self.upper, self.draw_lower, self.draw_upper = lo, hi, lo2, hi2

    def random(self, best: Arr) -> Arr:
        """Uniformly random in-limit poses, one per column of ``best`` (joints × m), whose idle
        joints it keeps."""
        lo, hi = self.draw_lower[:, None], self.draw_upper[:, None]
        q = lo + (hi - lo) * self.rng.random((lo.size, best.shape[1]))
        q[self.idle] = best[self.idle]
        return q

    def turned(self, best: Arr) -> Arr:
        """Random poses with the flip joint half a turn from ``best`` (joints × m); random poses
        when the tree has no joint to turn."""
        q = self.random(best)
        if self.flip is not None:
            j = self.flip
            lo, hi = self.lower[j], self.upper[j]
            v = best[j]
            # mirrors attempts.half_turn
            q[j] = np.clip(np.where(v + math.pi <= hi, v + math.pi, v - math.pi), lo, hi)
        return q

    def near(self, best: Arr) -> Arr:
        """``best`` (joints × m) with every joint moved by a normal step of ``NEAR_SPREAD`` × its
        range, clipped (mirrors attempts.near); the idle joints kept."""
        lo, hi = self.lower[:, None], self.upper[:, None]
        span = np.minimum(hi, best + math.pi) - np.maximum(lo, best - math.pi)
        q = np.clip(best + self.rng.normal(0.0, 1.0, best.shape) * NEAR_SPREAD * span, lo, hi)
        q[self.idle] = best[self.idle]
        return q
