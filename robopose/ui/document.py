"""What undo and redo restore and what is saved: the arm, its current pose and the targets.

Plain frozen data, no pygame. :class:`Document` is the undoable content, :class:`History` its
undo and redo stacks; the rest of the editor's state is in :mod:`robopose.ui.state`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

from robopose.model import Arm, JointTree, Pose
from robopose.solver import Target as SolverTarget

HISTORY_LIMIT = 200  # undo steps kept


class AimPreset(Enum):
    """Where a target asks its effector's axis to point (keys Q, Shift+Q, Alt+Q)."""

    DOWN = "down"
    """Straight down, ``(0, 0, −1)`` in the base frame: the gripper above a table."""
    FORWARD = "forward"
    """Along the base's x axis, away from the arm's front."""
    CURRENT = "keep current"
    """Wherever the effector's axis points in the pose on screen."""


@dataclass(frozen=True)
class Target:
    """A point [m] that effector ``effector`` should reach, with a solver ``weight`` (> 0), and
    optionally a ``direction`` (a unit vector in the base frame) its axis should point along
    (:attr:`robopose.model.Effector.direction`)."""

    effector: str
    position: tuple[float, float, float]
    weight: float = 1.0
    direction: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class Document:
    """The undoable content: the arm, its current pose and the targets (one per effector)."""

    arm: Arm
    pose: Pose
    targets: tuple[Target, ...] = ()

    @property
    def tree(self) -> JointTree:
        return self.arm.tree

    def target(self, effector: str | None) -> Target | None:
        for t in self.targets:
            if t.effector == effector:
                return t
        return None

    def with_target(self, target: Target) -> Document:
        """This document with ``target`` added, or replacing the one on the same effector."""
        others = tuple(t for t in self.targets if t.effector != target.effector)
        return replace(self, targets=(*others, target))

    def without_target(self, effector: str) -> Document:
        return replace(self, targets=tuple(t for t in self.targets if t.effector != effector))

    @property
    def target_positions(self) -> dict[str, tuple[float, float, float]]:
        """Each target's point [m], by effector."""
        return {t.effector: t.position for t in self.targets}

    @property
    def target_points(self) -> dict[str, tuple[float, float, float] | SolverTarget]:
        """Each target as the solver takes it, by effector: its point [m], or with a direction
        a :class:`robopose.solver.Target` asking for it too."""
        return {t.effector: t.position if t.direction is None else SolverTarget(t.position, t.direction)
                for t in self.targets}

    @property
    def target_weights(self) -> dict[str, float]:
        return {t.effector: t.weight for t in self.targets}


@dataclass(frozen=True)
class History:
    """Undo and redo stacks of documents (most recent last)."""

    undo: tuple[Document, ...] = ()
    redo: tuple[Document, ...] = ()

    def push(self, before: Document) -> History:
        return History((*self.undo, before)[-HISTORY_LIMIT:], ())
