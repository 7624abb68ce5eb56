"""The timeline and hardware panels inside the editor: routing, undo focus, the pose link.

:func:`route` sees every editor command first. Timeline, file and hardware commands go to
their panel's state; pointer actions on the timeline strip or the STOP button become strip
commands or a stop; typed entries and questions that belong to these panels are answered
here. Anything else is the editor's (``None``), and :func:`after_editor` notes when it edited
the document, so undo and redo act on the panel that was edited last.

The pose on screen follows the playhead while scrubbing or playing (without an undo step), and
a structure edit carries the animation over to the new joint tree (:func:`rebase`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from robopose.errors import RoboposeError
from robopose.model import Arm
from robopose.motion import Keyframe, PartialPose, PoseLibrary, Timeline
from robopose.ui.editor import library
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.state import SidePage, in_rect, stop_button_rect
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.layout import StripLayout
from robopose.ui.timeline.state import Focus, TimelineQuestion, TimelineState, with_animation

# -- commands that need the editor's state ---------------------------------------------------


@dataclass(frozen=True)
class KeyFromPose:
    """A key frame at the playhead from the pose on screen."""


@dataclass(frozen=True)
class KeyFromLibrary:
    """A key frame at the playhead from the selected library pose."""


@dataclass(frozen=True)
class TeachSelected:
    every: bool = False  # all servos instead of the selected joint


@dataclass(frozen=True)
class TorqueSelected:
    """Torque of the selected joint's servo on if it is off, else off."""


@dataclass(frozen=True)
class ToggleSidePage:
    pass


BRIDGE = (KeyFromPose, KeyFromLibrary, TeachSelected, TorqueSelected, ToggleSidePage)
TIMELINE_COMMANDS = tuple(te._HANDLERS) + tuple(tf._FILE_HANDLERS)
HARDWARE_COMMANDS = tuple(hs._HANDLERS)


def strip_layout(state) -> StripLayout:
    return StripLayout(*state.layout.strip)


def _timeline(state, ts: TimelineState, edit_focus: bool = True):
    """``state`` with timeline ``ts``; the pose on screen follows a moved playhead."""
    before = state.timeline
    changes = {"timeline": ts}
    if edit_focus and (ts.undo != before.undo or ts.redo != before.redo):
        changes["focus"] = Focus.TIMELINE
    if ts.message and ts.message != before.message:
        changes["message"] = ts.message
    if ts.question is not None and before.question is None:
        changes["question"] = _QUESTIONS[ts.question]
    out = replace(state, **changes)
    moved = ts.playhead != before.playhead or ts.animation != before.animation
    if moved and (ts.drag is not None or ts.playback.playing or ts.playhead != before.playhead):
        pose = ts.pose_at_playhead()
        if pose is not None:
            out = replace(out, doc=replace(out.doc, pose=pose.clip(out.tree)))
    return out


def _bridge(state, command):
    ts = state.timeline
    if isinstance(command, KeyFromPose):
        return te.apply_timeline(ts, te.AddKey(state.doc.pose))
    if isinstance(command, KeyFromLibrary):
        entry = library.selected(state)
        if entry is None:
            return replace(ts, message="the pose library is empty (P saves the current pose)")
        # an animation's own pose is keyed by its name, a config pose as the values it has
        pose = entry.values if entry.home is library.Home.ANIMATION else entry.over(state.doc.pose)
        return te.apply_timeline(ts, te.AddLibraryKey(entry.name, pose))
    return None


def _hardware_bridge(state, command):
    h = state.hardware
    joint = state.selected
    if isinstance(command, TeachSelected):
        joints = None if command.every or joint is None else (joint,)
        return hs.apply_hardware(h, hs.Teach(joints))
    if isinstance(command, TorqueSelected):
        if joint is None:
            return replace(h, message="select a joint first")
        return hs.apply_hardware(h, hs.SetTorque(not h.torque_of(joint), (joint,)))
    return None


def route(state, command):
    """The state after ``command`` when it belongs to the panels, else ``None``."""
    from robopose.ui import commands as c

    kind = type(command)
    if isinstance(command, hs.Stop):
        return replace(state, hardware=hs.apply_hardware(state.hardware, command),
                       timeline=replace(state.timeline, playback=replace(
                           state.timeline.playback, playing=False)),
                       message="STOP: the arm holds where it is")
    if state.question in _MINE and kind in (c.Answer, c.Cancel):
        yes = kind is c.Answer and command.yes
        state = replace(state, question=None)
        return _timeline(state, tf.answer(state.timeline, yes))
    if state.entry is not None and state.entry.purpose in ENTRY_PURPOSES:
        if kind is c.EntryCommit:
            return commit_entry(state, state.entry.purpose, state.entry.text)
        return None
    if state.question is not None or state.entry is not None:
        return None  # the editor's modal rules hold
    if kind in TIMELINE_COMMANDS:
        return _timeline(state, te.apply_timeline(state.timeline, command),
                         edit_focus=kind not in (te.TimelineUndo, te.TimelineRedo))
    if kind in (KeyFromPose, KeyFromLibrary):
        return _timeline(state, _bridge(state, command))
    if kind in HARDWARE_COMMANDS:
        return replace(state, hardware=hs.apply_hardware(state.hardware, command))
    if kind in (TeachSelected, TorqueSelected):
        return replace(state, hardware=_hardware_bridge(state, command))
    if kind is ToggleSidePage:
        side = SidePage.HARDWARE if state.side is SidePage.POSE else SidePage.POSE
        return replace(state, side=side)
    if kind is c.BeginEntry and command.purpose in ENTRY_PURPOSES:
        return replace(state, entry=c_entry(state, command.purpose))
    return _pointer(state, command) or _history(state, command)


def _pointer(state, command):
    from robopose.ui import commands as c

    ts = state.timeline
    kind = type(command)
    if kind is c.Press:
        if in_rect(stop_button_rect(state.layout.viewport), command.x, command.y):
            return route(state, hs.Stop())
        lay = strip_layout(state)
        if lay.contains(command.x, command.y):
            return _timeline(state, te.apply_timeline(ts, te.StripPress(
                command.x, command.y, lay, command.shift)))
        return None
    if ts.drag is not None and kind is c.Motion:
        return _timeline(state, te.apply_timeline(ts, te.StripMotion(command.x, command.y,
                                                                     strip_layout(state))))
    if ts.drag is not None and kind is c.Release:
        return _timeline(state, te.apply_timeline(ts, te.StripRelease()))
    return None


def _history(state, command):
    from robopose.ui import commands as c

    kind = type(command)
    if kind in (c.Undo, c.Redo) and state.focus is Focus.TIMELINE:
        stack = state.timeline.undo if kind is c.Undo else state.timeline.redo
        if stack:
            step = te.TimelineUndo() if kind is c.Undo else te.TimelineRedo()
            return _timeline(state, te.apply_timeline(state.timeline, step), edit_focus=False)
        return None
    if kind is c.RequestQuit and state.timeline.dirty and not state.dirty:
        from robopose.ui.state import Question

        return replace(state, question=Question.QUIT)
    return None


def after_editor(before, after):
    """The editor handled a command: focus moves to it when it edited the document, and a
    structure edit carries the animation over to the new arm."""
    if after.history.undo != before.history.undo:
        after = replace(after, focus=Focus.EDITOR)
    if after.doc.arm is not after.timeline.arm and after.doc.arm != after.timeline.arm:
        after = replace(after, timeline=rebase(after.timeline, after.doc.arm))
    return after


# -- typed entries and questions -------------------------------------------------------------


def _purposes():
    from robopose.ui.state import EntryPurpose, Question

    entries = (EntryPurpose.KEY_HOLD, EntryPurpose.ANIMATION_OPEN,
               EntryPurpose.ANIMATION_SAVE_AS, EntryPurpose.RENDER_FOLDER)
    questions = {TimelineQuestion.DISCARD_FOR_OPEN: Question.DISCARD_ANIMATION_OPEN,
                 TimelineQuestion.DISCARD_FOR_NEW: Question.DISCARD_ANIMATION_NEW}
    return entries, questions


ENTRY_PURPOSES, _QUESTIONS = _purposes()
_MINE = frozenset(_QUESTIONS.values())


def c_entry(state, purpose):
    """The typed-entry prompt for ``purpose``, prefilled with what is likely wanted."""
    from robopose.ui.state import Entry, EntryPurpose

    ts = state.timeline
    if purpose is EntryPurpose.KEY_HOLD:
        index = ts.selected
        text = f"{ts.timeline[index].hold:g}" if index is not None else "0"
    elif purpose is EntryPurpose.ANIMATION_OPEN:
        text = str(ts.recent[0]) if ts.recent else ""
    elif purpose is EntryPurpose.ANIMATION_SAVE_AS:
        text = str(ts.path) if ts.path is not None else str(Path.cwd() / "animation.yaml")
    else:
        stem = ts.path.stem if ts.path is not None else "animation"
        text = str(Path.cwd() / f"{stem}_frames")
    return Entry(purpose, text)


def commit_entry(state, purpose, text: str):
    from robopose.ui.state import EntryPurpose

    state = replace(state, entry=None)
    ts = state.timeline
    text = text.strip()
    if purpose is EntryPurpose.KEY_HOLD:
        try:
            command = te.SetHold(float(text))
        except ValueError:
            return replace(state, message=f"a hold is a number of seconds, got {text!r}")
    elif not text:
        return replace(state, message="no file name given")
    elif purpose is EntryPurpose.ANIMATION_OPEN:
        command = tf.OpenFile(Path(text).expanduser())
    elif purpose is EntryPurpose.ANIMATION_SAVE_AS:
        command = tf.SaveAnimationAs(Path(text).expanduser())
    else:
        command = tf.RenderFrames(Path(text).expanduser())
    return _timeline(state, te.apply_timeline(ts, command))


# -- a new joint structure -------------------------------------------------------------------


def _carry(arm: Arm, pose: PartialPose) -> dict[str, float]:
    return {n: v for n, v in pose.items() if n in arm.tree}


def rebase(ts: TimelineState, arm: Arm) -> TimelineState:
    """``ts`` over ``arm``: key poses keep the joints that still exist (new joints are left to
    interpolate from the keys that set them); undo history of the old structure is dropped."""
    if ts.animation.tree == arm.tree:
        return with_animation(replace(ts, arm=arm), ts.animation)
    try:
        library = PoseLibrary(arm.tree, {n: v for n, p in ts.timeline.library.items()
                                         if (v := _carry(arm, p))})
        keys = []
        for i, key in enumerate(ts.timeline.keys):
            values = _carry(arm, ts.timeline.resolved(i))
            if isinstance(key.pose, str) and key.pose in library:
                keys.append(replace(key, pose=key.pose))
            elif values:
                keys.append(replace(key, pose=PartialPose(arm.tree, values)))
        timeline = Timeline(arm.tree, [k for k in keys if isinstance(k, Keyframe)], library)
    except RoboposeError as exc:
        timeline = Timeline(arm.tree)
        message = f"the animation could not follow the new structure ({exc}); it is empty now"
    else:
        message = "the animation follows the new joint structure"
    animation = ts.animation.with_timeline(timeline)
    saved = ts.saved.with_timeline(Timeline(arm.tree)) if ts.saved.tree != arm.tree else ts.saved
    return with_animation(replace(ts, arm=arm, undo=(), redo=(), drag=None, saved=saved),
                          animation, message=message)
