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
from robopose.motion.turns import Turn, direction_angle, rotation_vector

#: Iterations per sample; a warm sample converges in two or three, a far one in tens.
MAX_ITERATIONS = 60
#: Damping of the least-squares step, relative to the arm's reach (units: [m]).
DAMPING = 1e-3


class TrackedSample(NamedTuple):
    """One solved sample: joint values (N,) in tree order, the effector's distance from its
    target point [m] and its angle from the target direction or frame [rad] (0 when free)."""

    q: np.ndarray
    residual: float
    angle: float = 0.0


class Goal(NamedTuple):
    """Where a sample wants the effector: ``point`` [m], and per the chain's :class:`Turn` a
    unit world ``direction`` for its axis or a world ``frame`` (3×3 rotation), else ``None``."""

    point: np.ndarray
    direction: np.ndarray | None = None
    frame: np.ndarray | None = None


class Placement(NamedTuple):
    """The effector's world point [m], axis (unit) and frame (3×3) at one pose."""

    point: np.ndarray
    direction: np.ndarray
    frame: np.ndarray


def _rotations(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rotations (K, 3, 3) by ``angles`` [rad] about the unit ``axis`` (Rodrigues' formula)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


class ChainJacobian:
    """The effector's Jacobians over the independent joints of its chain: position [m/rad,
    m/m] and angular [rad/rad, 0 for a prismatic joint]. Built once per tree, effector and turn.
    """

    def __init__(self, tree: JointTree, effector: str, turn: Turn = Turn.FREE) -> None:
        self.tree, self.turn = tree, turn
        eff = tree.effector(effector)
        self.joint = tree.index(eff.joint)
        self.point = np.asarray(eff.point, dtype=float)
        self.axis = np.asarray(eff.direction, dtype=float)
        self.rotation = np.asarray(eff.rotation, dtype=float).reshape(3, 3)
        chain = {tree.index(n) for n in tree.chain(eff.joint)}
        movable = [i for i in sorted(chain) if tree.kinds[i] is not JointKind.FIXED]
        mimic = tree.mimic_map
        lead = dict(zip(mimic.followers, zip(mimic.leaders, mimic.multipliers)))
        # variables: the independent joints that move the chain (a follower stands for its leader)
        variables = sorted({lead[i][0] if i in lead else i for i in movable})
        self.variables = np.array(variables, dtype=int)
        column = {v: k for k, v in enumerate(variables)}
        # chain joint movable[k] moves variable columns[k] at rate gains[k]
        self.joints = np.array(movable, dtype=int)
        self.columns = np.array([column[lead[i][0]] if i in lead else column[i] for i in movable], dtype=int)
        self.gains = np.array([lead[i][1] if i in lead else 1.0 for i in movable])
        self.revolute = np.array([tree.kinds[i] is JointKind.REVOLUTE for i in movable])
        self.local_axes = tree.axes[self.joints]

    def placement(self, q: np.ndarray) -> Placement:
        """Where the effector is at the complete pose ``q``."""
        end = joint_frames(self.tree, q)[self.joint]
        return Placement(end[:3, :3] @ self.point + end[:3, 3], end[:3, :3] @ self.axis,
                         end[:3, :3] @ self.rotation)

    def placements(self, q: np.ndarray) -> Placement:
        """Where the effector is at each complete pose of ``q`` (K, N): points (K, 3), axes
        (K, 3) and frames (K, 3, 3), the chain's transforms composed for all poses at once."""
        end, _ = self.chain_frames(q)
        r = end[:, :3, :3]
        return Placement(r @ self.point + end[:, :3, 3], r @ self.axis, r @ self.rotation)

    def chain_frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World frames at each pose of ``q`` (K, N): the effector joint's (K, 4, 4) and the
        moving chain joints' (K, M, 4, 4), in the order of ``joints``."""
        tree = self.tree
        end = np.broadcast_to(np.eye(4), (len(q), 4, 4))
        moving = np.empty((len(q), len(self.joints), 4, 4))
        slot = {int(j): m for m, j in enumerate(self.joints)}
        for name in tree.chain(tree.names[self.joint]):
            i = tree.index(name)
            local = np.broadcast_to(tree.origins[i], (len(q), 4, 4)).copy()
            if tree.kinds[i] is JointKind.REVOLUTE:
                local[:, :3, :3] = local[:, :3, :3] @ _rotations(tree.axes[i], q[:, i])
            elif tree.kinds[i] is JointKind.PRISMATIC:
                local[:, :3, 3] += np.outer(q[:, i], tree.origins[i][:3, :3] @ tree.axes[i])
            end = end @ local
            if i in slot:
                moving[:, slot[i]] = end
        return end, moving

    def at(self, q: np.ndarray) -> tuple[Placement, np.ndarray, np.ndarray]:
        """(placement, position Jacobian (3, V), angular Jacobian (3, V)) at the pose ``q``."""
        frames = joint_frames(self.tree, q)
        end = frames[self.joint]
        p = end[:3, :3] @ self.point + end[:3, 3]
        f = frames[self.joints]
        axes = np.einsum("kij,kj->ki", f[:, :3, :3], self.local_axes)
        lever = p - f[:, :3, 3]
        turning = np.where(self.revolute[:, None], axes, 0.0)
        moving = np.where(self.revolute[:, None], np.cross(axes, lever), axes)
        jp = np.zeros((len(self.variables), 3))
        jw = np.zeros((len(self.variables), 3))
        np.add.at(jp, self.columns, self.gains[:, None] * moving)
        np.add.at(jw, self.columns, self.gains[:, None] * turning)
        jp, jw = jp.T, jw.T
        return Placement(p, end[:3, :3] @ self.axis, end[:3, :3] @ self.rotation), jp, jw

    def errors(self, placement: Placement, goal: Goal) -> tuple[float, float]:
        """(distance [m], angle [rad]) of ``placement`` from ``goal``."""
        distance = float(np.linalg.norm(goal.point - placement.point))
        if self.turn is Turn.DIRECTION and goal.direction is not None:
            return distance, direction_angle(placement.direction, goal.direction)
        if self.turn is Turn.FRAME and goal.frame is not None:
            return distance, float(np.linalg.norm(rotation_vector(goal.frame @ placement.frame.T)))
        return distance, 0.0

    def rows(self, q: np.ndarray, goal: Goal) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(residual rows, Jacobian rows (R, V), distance [m], angle [rad]) at ``q``; the
        angular rows are in units of the reach, so a radian weighs as much as a reach."""
        placement, jp, jw = self.at(q)
        distance, angle = self.errors(placement, goal)
        scale = self.tree.reach
        e, j = [goal.point - placement.point], [jp]
        if self.turn is Turn.DIRECTION and goal.direction is not None:
            e.append(scale * (goal.direction - placement.direction))
            j.append(scale * np.cross(jw.T, placement.direction).T)
        elif self.turn is Turn.FRAME and goal.frame is not None:
            e.append(scale * rotation_vector(goal.frame @ placement.frame.T))
            j.append(scale * jw)
        return np.concatenate(e), np.vstack(j), distance, angle


def solve_sample(chain: ChainJacobian, start: np.ndarray, reference: np.ndarray,
                 goal: Goal, tol: float, angle_tol: float = 0.0) -> TrackedSample:
    """The pose nearest ``reference`` (in the chain's null space) that puts the effector on
    ``goal``, iterated from ``start`` (N,) until it is within ``tol`` [m] and ``angle_tol``
    [rad].

    Joints off the chain are set from ``reference``. More than the tolerances left means the
    goal is out of reach from here (or past a limit).
    """
    tree = chain.tree
    lower, upper = tree.lower[chain.variables], tree.upper[chain.variables]
    damping = (DAMPING * tree.reach) ** 2
    q = np.array(reference, dtype=float)
    q[chain.variables] = np.clip(start[chain.variables], lower, upper)
    q = tree.complete(q)
    x = q[chain.variables]
    target = reference[chain.variables]
    distance = angle = np.inf
    for _ in range(MAX_ITERATIONS):
        e, jac, distance, angle = chain.rows(q, goal)
        if distance <= tol and angle <= angle_tol:
            break
        free = np.ones(len(x), dtype=bool)
        while True:  # a joint at a limit that the step pushes outwards sits this one out
            j = jac[:, free]
            inv = j.T @ np.linalg.inv(j @ j.T + damping * np.eye(len(e)))
            pull = target[free] - x[free]
            step = inv @ e + pull - inv @ (j @ pull)
            blocked = ((x[free] <= lower[free]) & (step < 0)) | ((x[free] >= upper[free]) & (step > 0))
            if not blocked.any():
                break
            free[np.flatnonzero(free)[blocked]] = False
            if not free.any():
                return TrackedSample(q, distance, angle)
        x = x.copy()
        x[free] = np.clip(x[free] + step, lower[free], upper[free])
        q[chain.variables] = x
        q = tree.complete(q)
    return TrackedSample(q, distance, angle)
