"""Animation files in the timeline panel: open, save (atomic), save-as, recent files, the
unsaved-changes prompt, and carrying out the file effects.

The commands only ask for file work (the file effects of :mod:`robopose.ui.effects`); the
runner (:mod:`robopose.ui.runner`) does it through an :class:`AnimationStorage` (the config
layer's ``load_animation`` / ``save_animation``) and feeds the outcome back as a command
(:class:`Opened`, :class:`SavedAnimation`, :class:`FileFailed`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Protocol, get_args

from robopose.config.files import read_text
from robopose.errors import RoboposeError
from robopose.model import Arm
from robopose.motion import Animation, Timeline
from robopose.ui import effects as fx
from robopose.ui.editor.recovery import write_atomic
from robopose.ui.timeline.dope_state import TimeView
from robopose.ui.timeline.state import (
    TimelineQuestion,
    TimelineState,
    edited,
    new_animation,
    with_animation,
)
from robopose.ui.timeline.transport import Transport

RECENT_LIMIT = 8
RECENT_NAME = "recent_animations.txt"


class AnimationStorage(Protocol):
    """How animations are read and written (``robopose.config.animation_file`` provides these)."""

    def load_animation(self, path: Path, arm: Arm) -> Animation: ...

    def save_animation(self, animation: Animation, path: Path) -> Animation: ...


@dataclass(frozen=True)
class OpenFile:
    path: Path


@dataclass(frozen=True)
class OpenRecent:
    index: int = 0  # into the recent list, most recent first


@dataclass(frozen=True)
class NewAnimation:
    pass


@dataclass(frozen=True)
class SaveAnimation:
    pass


@dataclass(frozen=True)
class SaveAnimationAs:
    path: Path


@dataclass(frozen=True)
class RenderFrames:
    folder: Path


@dataclass(frozen=True)
class TimelineAnswer:
    yes: bool


@dataclass(frozen=True)
class Opened:
    """Reported by the app: ``animation`` was read from ``path``."""

    animation: Animation
    path: Path


@dataclass(frozen=True)
class SavedAnimation:
    """Reported by the app: the animation as written (``source`` set)."""

    animation: Animation


@dataclass(frozen=True)
class FileFailed:
    message: str


@dataclass(frozen=True)
class RenderProgress:
    done: int
    total: int


FileCommand = (
    OpenFile | OpenRecent | NewAnimation | SaveAnimation | SaveAnimationAs | RenderFrames
    | TimelineAnswer | Opened | SavedAnimation | FileFailed | RenderProgress
)
FILE_COMMANDS = get_args(FileCommand)


# -- recent files ----------------------------------------------------------------------------


def config_dir() -> Path:
    """The user's robopose settings folder (``$XDG_CONFIG_HOME/robopose``, else ~/.config)."""
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "robopose"


def recent_path() -> Path:
    return config_dir() / RECENT_NAME


def read_recent(path: Path) -> tuple[Path, ...]:
    """The recent-files list in ``path`` (one path a line), or empty when unreadable."""
    try:
        lines = read_text(path).splitlines()
    except (OSError, RoboposeError):
        return ()
    return tuple(Path(s) for s in dict.fromkeys(s.strip() for s in lines) if s)[:RECENT_LIMIT]


def write_recent(path: Path, recent: Sequence[Path]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, "".join(f"{p}\n" for p in recent))


def pushed(recent: Sequence[Path], path: Path) -> tuple[Path, ...]:
    """``recent`` with ``path`` first (once), at most :data:`RECENT_LIMIT` long."""
    path = Path(os.path.abspath(path))
    return (path, *(p for p in recent if p != path))[:RECENT_LIMIT]


def _remember(state: TimelineState, path: Path) -> TimelineState:
    recent = pushed(state.recent, path)
    effects = state.effects
    if state.recent_file is not None:
        effects = (*effects, fx.WriteRecent(state.recent_file, recent))
    return replace(state, recent=recent, effects=effects)


# -- commands --------------------------------------------------------------------------------


def _effect(state: TimelineState, effect: fx.FileEffect, message: str) -> TimelineState:
    return replace(state, effects=(*state.effects, effect), message=message)


def open_file(state: TimelineState, path: Path) -> TimelineState:
    if state.dirty:
        return replace(state, question=TimelineQuestion.DISCARD_FOR_OPEN, pending_open=Path(path))
    return _effect(state, fx.ReadAnimation(Path(path)), f"opening {path} ...")


def open_recent(state: TimelineState, index: int) -> TimelineState:
    if not 0 <= index < len(state.recent):
        return replace(state, message="no recent animation files" if not state.recent else
                       f"recent files: 0..{len(state.recent) - 1}")
    return open_file(state, state.recent[index])


def new(state: TimelineState) -> TimelineState:
    if state.dirty:
        return replace(state, question=TimelineQuestion.DISCARD_FOR_NEW)
    return _fresh(state)


def _fresh(state: TimelineState) -> TimelineState:
    arm_path = state.arm_file.name if state.arm_file is not None else state.animation.arm_path
    animation = new_animation(state.arm, arm_path)
    return with_animation(state, animation, saved=animation, path=None, undo=(), redo=(),
                          selected=None, playhead=0.0, message="new animation",
                          **another_animation(state))


def another_animation(state: TimelineState) -> dict[str, Any]:
    """What goes with the animation when another one comes: the play and loop ranges, the
    sheet's selection, drag and zoom (its clipboard and what it shows stay; the markers are
    the animation's own)."""
    sheet = replace(state.sheet, selection=frozenset(), drag=None, view=TimeView())
    return {"transport": Transport(), "sheet": sheet}


def arm_path_for(state: TimelineState, path: Path) -> Path:
    """How the file at ``path`` names the arm config: relative to its own folder when the
    arm's file is known, else as the animation already names it."""
    if state.arm_file is None:
        return state.animation.arm_path
    try:
        return Path(os.path.relpath(os.path.abspath(state.arm_file),
                                    os.path.abspath(Path(path).parent)))
    except ValueError:  # another drive (Windows)
        return Path(os.path.abspath(state.arm_file))


def save(state: TimelineState) -> TimelineState:
    if state.path is None:
        return replace(state, message="no animation file yet: save as (Ctrl+Shift+E)")
    return save_as(state, state.path)


def save_as(state: TimelineState, path: Path) -> TimelineState:
    path = Path(path)
    if path.suffix.lower() not in (".yaml", ".yml"):
        path = path.with_suffix(".yaml")
    animation = replace(state.animation, arm_path=arm_path_for(state, path))
    return _effect(state, fx.WriteAnimation(animation, path), f"saving {path} ...")


def render(state: TimelineState, folder: Path) -> TimelineState:
    if state.duration <= 0.0:
        return replace(state, message="nothing to render: add two key frames")
    return _effect(state, fx.RenderAnimation(state.animation, Path(folder)),
                   f"rendering to {folder} ...")


def answer(state: TimelineState, yes: bool) -> TimelineState:
    question, pending = state.question, state.pending_open
    state = replace(state, question=None, pending_open=None)
    if not yes or question is None:
        return replace(state, message="kept the unsaved animation")
    if question is TimelineQuestion.DISCARD_FOR_OPEN and pending is not None:
        return _effect(state, fx.ReadAnimation(pending), f"opening {pending} ...")
    return _fresh(state)


def opened(state: TimelineState, animation: Animation, path: Path) -> TimelineState:
    state = with_animation(state, animation, saved=animation, path=Path(path), undo=(), redo=(),
                           selected=None, playhead=0.0, drag=None, **another_animation(state),
                           message=f"opened {path}: {len(animation.timeline)} key frames, "
                                   f"{animation.duration:.2f} s")
    return _remember(state, Path(path))


def restored(state: TimelineState, animation: Animation) -> TimelineState:
    """``state`` with the unsaved ``animation`` of a recovery file, as one undo step; it belongs
    to the file ``animation.source`` (None: never saved) and stays unsaved."""
    path = animation.source
    saved = state.saved if path is not None and path == state.path else \
        animation.with_timeline(Timeline(state.arm.tree))  # what the disk holds is not known
    return edited(state, animation, "restored the unsaved animation", path=path, saved=saved)


def saved(state: TimelineState, animation: Animation) -> TimelineState:
    path = animation.source or state.path
    state = with_animation(state, animation, saved=animation, path=path,
                           message=f"saved {path}")
    return _remember(state, path) if path is not None else state


def apply_file_command(state: TimelineState, command: FileCommand) -> TimelineState:
    """The timeline state after a file command (its file work queued as effects)."""
    match command:
        case OpenFile(path):
            return open_file(state, path)
        case OpenRecent(index):
            return open_recent(state, index)
        case NewAnimation():
            return new(state)
        case SaveAnimation():
            return save(state)
        case SaveAnimationAs(path):
            return save_as(state, path)
        case RenderFrames(folder):
            return render(state, folder)
        case TimelineAnswer(yes):
            return answer(state, yes)
        case Opened(animation, path):
            return opened(state, animation, path)
        case SavedAnimation(animation):
            return saved(state, animation)
        case FileFailed(message):
            return replace(state, message=message, render_progress=None)
        case RenderProgress(done, total):
            return replace(state, render_progress=None if done >= total else (done, total),
                           message=f"rendered {done} of {total} frames")
    raise TypeError(f"not a timeline file command: {command!r}")
