"""Animation files in the timeline panel: open, save (atomic), save-as, recent files, the
unsaved-changes prompt, and carrying out the file effects.

The commands only ask for file work (:class:`~robopose.ui.timeline.state.FileEffect`);
:func:`perform_files` does it through an :class:`AnimationStorage` (the config layer's
``load_animation`` / ``save_animation``) and feeds the outcome back as a command.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Protocol

from robopose.config.files import read_text
from robopose.errors import RoboposeError
from robopose.model import Arm
from robopose.motion import Animation, Timeline
from robopose.ui.timeline.state import (
    FileEffect,
    FileEffectKind,
    TimelineQuestion,
    TimelineState,
    edited,
    new_animation,
    with_animation,
)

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
    from robopose.ui.editor.recovery import write_atomic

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
        effects = (*effects, FileEffect(FileEffectKind.REMEMBER, state.recent_file, recent=recent))
    return replace(state, recent=recent, effects=effects)


# -- commands --------------------------------------------------------------------------------


def _effect(state: TimelineState, effect: FileEffect, message: str) -> TimelineState:
    return replace(state, effects=(*state.effects, effect), message=message)


def open_file(state: TimelineState, path: Path) -> TimelineState:
    if state.dirty:
        return replace(state, question=TimelineQuestion.DISCARD_FOR_OPEN, pending_open=Path(path))
    return _effect(state, FileEffect(FileEffectKind.OPEN, Path(path)), f"opening {path} ...")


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
                          selected=None, playhead=0.0, message="new animation")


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
    return _effect(state, FileEffect(FileEffectKind.SAVE, path, animation), f"saving {path} ...")


def render(state: TimelineState, folder: Path) -> TimelineState:
    if state.duration <= 0.0:
        return replace(state, message="nothing to render: add two key frames")
    return _effect(state, FileEffect(FileEffectKind.RENDER, Path(folder), state.animation),
                   f"rendering to {folder} ...")


def answer(state: TimelineState, yes: bool) -> TimelineState:
    question, pending = state.question, state.pending_open
    state = replace(state, question=None, pending_open=None)
    if not yes or question is None:
        return replace(state, message="kept the unsaved animation")
    if question is TimelineQuestion.DISCARD_FOR_OPEN and pending is not None:
        return _effect(state, FileEffect(FileEffectKind.OPEN, pending), f"opening {pending} ...")
    return _fresh(state)


def opened(state: TimelineState, animation: Animation, path: Path) -> TimelineState:
    state = with_animation(state, animation, saved=animation, path=Path(path), undo=(), redo=(),
                           selected=None, playhead=0.0, drag=None,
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


_FILE_HANDLERS = {
    OpenFile: lambda s, c: open_file(s, c.path),
    OpenRecent: lambda s, c: open_recent(s, c.index),
    NewAnimation: lambda s, c: new(s),
    SaveAnimation: lambda s, c: save(s),
    SaveAnimationAs: lambda s, c: save_as(s, c.path),
    RenderFrames: lambda s, c: render(s, c.folder),
    TimelineAnswer: lambda s, c: answer(s, c.yes),
    Opened: lambda s, c: opened(s, c.animation, c.path),
    SavedAnimation: lambda s, c: saved(s, c.animation),
    FileFailed: lambda s, c: replace(s, message=c.message, render_progress=None),
    RenderProgress: lambda s, c: replace(
        s, render_progress=None if c.done >= c.total else (c.done, c.total),
        message=f"rendered {c.done} of {c.total} frames"),
}


def apply_file_command(state: TimelineState, command) -> TimelineState:
    handler = _FILE_HANDLERS.get(type(command))
    if handler is None:
        raise TypeError(f"not a timeline command: {command!r}")
    return handler(state, command)


# -- effects ---------------------------------------------------------------------------------


def perform_files(state: TimelineState, storage: AnimationStorage | None) -> TimelineState:
    """Do the pending open, save and remember effects; render effects stay for the app's
    render job (see :mod:`robopose.ui.timeline.render_job`)."""
    effects = state.effects
    keep = tuple(e for e in effects if e.kind is FileEffectKind.RENDER)
    state = replace(state, effects=keep)
    for effect in effects:
        if effect.kind is FileEffectKind.RENDER:
            continue
        try:
            if effect.kind is FileEffectKind.REMEMBER:
                write_recent(effect.path, effect.recent)
                continue
            if storage is None:
                raise RoboposeError("animation files are not available here")
            if effect.kind is FileEffectKind.OPEN:
                animation = storage.load_animation(effect.path, state.arm)
                state = opened(state, animation, effect.path)
            elif effect.kind is FileEffectKind.SAVE:
                if not effect.path.parent.is_dir():  # a typo should not make folders
                    raise RoboposeError(f"no folder {effect.path.parent}")
                state = saved(state, storage.save_animation(effect.animation, effect.path))
        except (RoboposeError, OSError) as exc:
            state = replace(state, message=f"{effect.kind.value} failed: {exc}")
    if any(e.kind is FileEffectKind.REMEMBER for e in state.effects):
        return perform_files(state, storage)
    return state
