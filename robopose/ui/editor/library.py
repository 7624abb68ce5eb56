"""The one pose library the editor shows: the arm config's poses, then the animation's own.

Each entry says where it lives (:class:`Home`), so the side panel can show it and a key frame
made from an animation pose refers to that pose by name. ``EditorState.library_index`` indexes
:func:`entries`; the config's poses come first, so an index below their count is also an
index into ``state.library``.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from robopose.model import Pose
from robopose.motion import PartialPose
from robopose.ui.state import EditorState


class Home(Enum):
    """Where a library pose lives: saved with the arm config, or in the animation file."""

    CONFIG = "config"
    ANIMATION = "animation"


@dataclass(frozen=True)
class LibraryPose:
    """A named pose and where it lives; ``values`` are the joints it sets [rad or m]."""

    name: str
    home: Home
    values: PartialPose

    def over(self, base: Pose) -> Pose:
        """``base`` with this pose's joints set."""
        return self.values.over(base)


def entries(state: EditorState) -> tuple[LibraryPose, ...]:
    """The config's poses, then the animation's (when it is for this joint structure)."""
    tree = state.tree
    out = [LibraryPose(name, Home.CONFIG, PartialPose.from_pose(tree, pose))
           for name, pose in state.library]
    ts = state.timeline
    if ts is not None and ts.timeline.tree.names == tree.names:
        library = ts.timeline.library
        out += [LibraryPose(name, Home.ANIMATION, library[name]) for name in library]
    return tuple(out)


def selected(state: EditorState) -> LibraryPose | None:
    """The entry ``state.library_index`` points at, if there is one."""
    found = entries(state)
    return found[state.library_index] if 0 <= state.library_index < len(found) else None
