"""Editor commands and ``apply(state, command) -> state``: all editor behaviour, no pygame.

A command is a small frozen dataclass: what the user asked for (``Nudge(+1)``, ``Undo()``) or a
raw pointer action in window pixels (``Press(x, y, button)``). :mod:`robopose.ui.input` makes
them from pygame events; tests build them directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from robopose.motion import Animation
from robopose.ui import spine as timeline_panels
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.editor import editing, posing, session
from robopose.ui.state import Document, EditorState, EntryPurpose


class Button(Enum):
    LEFT = 1
    MIDDLE = 2
    RIGHT = 3


# -- pointer ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Press:
    x: float
    y: float
    button: Button = Button.LEFT
    shift: bool = False


@dataclass(frozen=True)
class Motion:
    x: float
    y: float


@dataclass(frozen=True)
class Release:
    x: float
    y: float
    button: Button = Button.LEFT


@dataclass(frozen=True)
class DoubleClick:
    x: float
    y: float
    button: Button = Button.LEFT


@dataclass(frozen=True)
class Wheel:
    x: float
    y: float
    steps: float  # > 0 zooms in


# -- posing and solving ----------------------------------------------------------------------


@dataclass(frozen=True)
class SelectJoint:
    offset: int = 1


@dataclass(frozen=True)
class Nudge:
    steps: int = 1
    large: bool = False


@dataclass(frozen=True)
class SetJoint:
    name: str
    value: float  # [rad or m]


@dataclass(frozen=True)
class SolveStep:
    pass


@dataclass(frozen=True)
class SolveFull:
    pass


@dataclass(frozen=True)
class ToggleAvoidance:
    """Solve targets clear of collisions, or not."""


@dataclass(frozen=True)
class RemoveSelectedTarget:
    pass


@dataclass(frozen=True)
class ScaleWeight:
    factor: float


# -- view ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SetView:
    preset: ViewPreset


@dataclass(frozen=True)
class FitView:
    pass


@dataclass(frozen=True)
class Resize:
    width: int
    height: int


# -- text entry and questions ----------------------------------------------------------------


@dataclass(frozen=True)
class BeginEntry:
    purpose: EntryPurpose


@dataclass(frozen=True)
class EntryInput:
    text: str


@dataclass(frozen=True)
class EntryBackspace:
    pass


@dataclass(frozen=True)
class EntryCommit:
    pass


@dataclass(frozen=True)
class Answer:
    yes: bool


@dataclass(frozen=True)
class Cancel:
    """Escape: leave the entry, the question, the help or the drag, whichever is open."""


# -- history, files, session -----------------------------------------------------------------


@dataclass(frozen=True)
class Undo:
    pass


@dataclass(frozen=True)
class Redo:
    pass


@dataclass(frozen=True)
class ToggleHelp:
    pass


@dataclass(frozen=True)
class RequestQuit:
    pass


@dataclass(frozen=True)
class Save:
    pass


@dataclass(frozen=True)
class Saved:
    """Reported by the app after a save: the arm as written (``source`` set)."""

    doc: Document


@dataclass(frozen=True)
class Failed:
    """Reported by the app when file I/O failed."""

    message: str


@dataclass(frozen=True)
class Tick:
    """Time passed; ``now`` [s] on the app's clock (drives the autosave)."""

    now: float


@dataclass(frozen=True)
class OfferRestore:
    """The app found a recovery file at start: ask whether to restore ``doc`` (and the unsaved
    ``animation`` it kept, if any)."""

    doc: Document
    animation: Animation | None = None


# -- pose library and structure --------------------------------------------------------------


@dataclass(frozen=True)
class LibrarySelect:
    offset: int = 1


@dataclass(frozen=True)
class LibraryApply:
    pass


@dataclass(frozen=True)
class LibraryDelete:
    pass


@dataclass(frozen=True)
class MirrorPose:
    pass


@dataclass(frozen=True)
class AddChildJoint:
    pass


@dataclass(frozen=True)
class RemoveSelectedJoint:
    pass


@dataclass(frozen=True)
class CycleKind:
    pass


Command = (
    Press | Motion | Release | DoubleClick | Wheel | SelectJoint | Nudge | SetJoint | SolveStep
    | SolveFull | ToggleAvoidance | RemoveSelectedTarget | ScaleWeight | SetView | FitView
    | Resize | BeginEntry | EntryInput | EntryBackspace | EntryCommit | Answer | Cancel | Undo
    | Redo | ToggleHelp | RequestQuit | Save | Saved | Failed | Tick | OfferRestore
    | LibrarySelect | LibraryApply | LibraryDelete | MirrorPose | AddChildJoint
    | RemoveSelectedJoint | CycleKind
)


def _press(state: EditorState, c: Press) -> EditorState:
    if not state.layout.in_viewport(c.x, c.y):
        return state
    pan = c.button is not Button.LEFT or c.shift
    return posing.press(state, c.x, c.y, pan)


def _double(state: EditorState, c: DoubleClick) -> EditorState:
    if not state.layout.in_viewport(c.x, c.y):
        return state
    state = posing.release(state)
    if c.button is Button.LEFT:
        return posing.add_target(state, c.x, c.y)
    if c.button is Button.RIGHT:
        from robopose.ui.editor.picking import target_at

        return posing.remove_target(state, target_at(state.camera, state.doc, c.x, c.y))
    return state


_HANDLERS = {
    Press: _press,
    Motion: lambda s, c: posing.motion(s, c.x, c.y),
    Release: lambda s, c: posing.release(s),
    DoubleClick: _double,
    Wheel: lambda s, c: session.zoom(s, c.x, c.y, c.steps),
    SelectJoint: lambda s, c: posing.select_joint(s, c.offset),
    Nudge: lambda s, c: posing.nudge(s, c.steps, c.large),
    SetJoint: lambda s, c: posing.set_joint(s, c.name, c.value),
    SolveStep: lambda s, c: posing.solve_step(s),
    SolveFull: lambda s, c: posing.solve_full(s),
    ToggleAvoidance: lambda s, c: posing.toggle_avoidance(s),
    RemoveSelectedTarget: lambda s, c: posing.remove_target(s, s.selected_target),
    ScaleWeight: lambda s, c: posing.scale_weight(s, c.factor),
    SetView: lambda s, c: session.set_view(s, c.preset),
    FitView: lambda s, c: session.fit_view(s),
    Resize: lambda s, c: session.resize(s, c.width, c.height),
    BeginEntry: lambda s, c: editing.begin_entry(s, c.purpose),
    EntryInput: lambda s, c: editing.entry_input(s, c.text),
    EntryBackspace: lambda s, c: editing.entry_backspace(s),
    EntryCommit: lambda s, c: editing.entry_commit(s),
    Answer: lambda s, c: session.answer(s, c.yes),
    Cancel: lambda s, c: session.cancel(s),
    Undo: lambda s, c: session.undo(s),
    Redo: lambda s, c: session.redo(s),
    ToggleHelp: lambda s, c: session.toggle_help(s),
    RequestQuit: lambda s, c: session.request_quit(s),
    Save: lambda s, c: session.save(s),
    Saved: lambda s, c: session.saved(s, c.doc),
    Failed: lambda s, c: session.failed(s, c.message),
    Tick: lambda s, c: session.tick(s, c.now),
    OfferRestore: lambda s, c: session.offer_restore(s, c.doc, c.animation),
    LibrarySelect: lambda s, c: editing.library_select(s, c.offset),
    LibraryApply: lambda s, c: editing.library_apply(s),
    LibraryDelete: lambda s, c: editing.library_delete(s),
    MirrorPose: lambda s, c: editing.mirror_pose(s),
    AddChildJoint: lambda s, c: editing.add_child_joint(s),
    RemoveSelectedJoint: lambda s, c: editing.ask_remove_joint(s),
    CycleKind: lambda s, c: editing.cycle_kind(s),
}

# While a question or a text entry is open, only these reach the state.
_MODAL = {Answer, Cancel, EntryInput, EntryBackspace, EntryCommit, Resize, Tick, Saved, Failed,
          Motion}


def apply(state: EditorState, command: Command) -> EditorState:
    """The state after ``command``. Never raises for user mistakes: they become a message.

    The timeline and hardware panels see each command first (see
    :mod:`robopose.ui.spine`)."""
    if state.timeline is not None:
        routed = timeline_panels.route(state, command)
        if routed is not None:
            return routed
    if (state.question is not None or state.entry is not None) and type(command) not in _MODAL:
        return state
    handler = _HANDLERS.get(type(command))
    if handler is None:
        raise TypeError(f"not an editor command: {command!r}")
    out = handler(state, command)
    return timeline_panels.after_editor(state, out) if state.timeline is not None else out
