"""Joint values that put one effector on a moving target, sample after sample.

A straight-line segment (:mod:`robopose.motion.cartesian`) asks for the effector at a point
[m] per sample while the rest of the arm follows the timeline's joint-space motion. Each
sample is solved warm from the previous one by damped least squares on the effector's chain,
with the timeline's own pose at that time as the secondary task in the chain's null space: a
redundant arm (the OpenMANIPULATOR-X's wrist pitch, a 6-DOF arm's wrist) then arrives at the
next key's pose and not at some other pose with the effector in the same place. Joints off the
chain take the timeline's values. Limits hold: a joint pushed past one stops there and the
others carry on without it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from robopose.model import JointKind, JointTree
from robopose.model.kinematics import joint_frames

#: Iterations per sample; a warm sample converges in two or three, a far one in tens.
MAX_ITERATIONS = 60
#: Damping of the least-squares step, relative to the arm's reach (units: [m]).
DAMPING = 1e-3


class TrackedSample(NamedTuple):
    """One solved sample: joint values (N,) in tree order and the effector's residual [m]."""

    q: np.ndarray
    residual: float


class ChainJacobian:
    """The effector's position Jacobian [m/rad, m/m] over the independent joints of its chain.

    Built once per tree and effector; :meth:`at` evaluates it and the effector's position.
    """

    def __init__(self, tree: JointTree, effector: str) -> None:
        self.tree = tree
        eff = tree.effector(effector)
        self.joint = tree.index(eff.joint)
        self.point = np.asarray(eff.point, dtype=float)
        chain = {tree.index(n) for n in tree.chain(eff.joint)}
        movable = [i for i in sorted(chain) if tree.kinds[i] is not JointKind.FIXED]
        mimic = tree.mimic_map
        lead = dict(zip(mimic.followers, zip(mimic.leaders, mimic.multipliers)))
        # variables: the independent joints that move the chain (a follower stands for its leader)
        variables = sorted({lead[i][0] if i in lead else i for i in movable})
        self.variables = np.array(variables, dtype=int)
        column = {v: k for k, v in enumerate(variables)}
        # chain joint i moves variable column[...] at rate `gain`
        self.terms = [(i, column[lead[i][0]] if i in lead else column[i],
                       lead[i][1] if i in lead else 1.0) for i in movable]

    def at(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(position (3,) [m], Jacobian (3, V)) at the complete pose ``q``."""
        frames = joint_frames(self.tree, q)
        end = frames[self.joint]
        p = end[:3, :3] @ self.point + end[:3, 3]
        jac = np.zeros((3, len(self.variables)))
        for i, col, gain in self.terms:
            axis = frames[i, :3, :3] @ self.tree.axes[i]
            if self.tree.kinds[i] is JointKind.REVOLUTE:
                jac[:, col] += gain * np.cross(axis, p - frames[i, :3, 3])
            else:
                jac[:, col] += gain * axis
        return p, jac


def solve_sample(chain: ChainJacobian, start: np.ndarray, reference: np.ndarray,
                 target: np.ndarray, tol: float) -> TrackedSample:
    """The pose nearest ``reference`` (in the chain's null space) that puts the effector on
    ``target`` [m], iterated from ``start`` (N,) until the residual is at most ``tol`` [m].

    Joints off the chain are set from ``reference``. The residual returned is the distance left
    [m]; more than ``tol`` means the target is out of reach from here (or past a limit).
    """
    tree = chain.tree
    lower, upper = tree.lower[chain.variables], tree.upper[chain.variables]
    damping = (DAMPING * tree.reach) ** 2
    q = np.array(reference, dtype=float)
    q[chain.variables] = start[chain.variables]
    q = tree.complete(q)
    x = q[chain.variables]
    residual = np.inf
    for _ in range(MAX_ITERATIONS):
        p, jac = chain.at(q)
        e = target - p
        residual = float(np.linalg.norm(e))
        if residual <= tol:
            break
        free = np.ones(len(x), dtype=bool)
        while True:  # a joint at a limit that the step pushes outwards sits this one out
            j = jac[:, free]
            inv = j.T @ np.linalg.inv(j @ j.T + damping * np.eye(3))
            pull = reference[chain.variables][free] - x[free]
            step = inv @ e + pull - inv @ (j @ pull)
            blocked = ((x[free] <= lower[free]) & (step < 0)) | ((x[free] >= upper[free]) & (step > 0))
            if not blocked.any():
                break
            free[np.flatnonzero(free)[blocked]] = False
            if not free.any():
                return TrackedSample(q, residual)
        x = x.copy()
        x[free] = np.clip(x[free] + step, lower[free], upper[free])
        q[chain.variables] = x
        q = tree.complete(q)
    return TrackedSample(q, residual)
