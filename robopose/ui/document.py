"""What undo and redo restore and what is saved: the arm, its current pose and the targets.

Plain frozen data, no pygame. :class:`Document` is the undoable content, :class:`History` its
undo and redo stacks; the rest of the editor's state is in :mod:`robopose.ui.state`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from robopose.model import Arm, JointTree, Pose

HISTORY_LIMIT = 200  # undo steps kept


@dataclass(frozen=True)
class Target:
    """A point [m] that effector ``effector`` should reach, with a solver ``weight`` (> 0)."""

    effector: str
    position: tuple[float, float, float]
    weight: float = 1.0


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
    def target_points(self) -> dict[str, tuple[float, float, float]]:
        return {t.effector: t.position for t in self.targets}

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
