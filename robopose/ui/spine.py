"""The editor's spine: ``apply(state, command) -> state``, the one function every command goes
through, pure and without pygame.

Any command of the union :data:`robopose.ui.commands.Command` — the editor's, the timeline's,
its files', the hardware panel's, and the outcomes the runner reports back — is applied here, by
its type, to the part of the state it belongs to. Then, the same way for every command:

- the undo focus moves to the part whose history the command changed (editor or timeline), so
  Ctrl+Z acts on what was edited last;
- a structure edit carries the animation over to the new joint tree
  (:func:`robopose.ui.timeline.state.rebase`);
- the effects the panel states queued (file work, bus work) join the editor state's one queue,
  which the runner (:mod:`robopose.ui.runner`) carries out.

The pose on screen follows the timeline's playhead while scrubbing or playing (without an undo
step). While a question or a typed entry is open only :data:`MODAL` commands reach the state.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from robopose.ui import commands as c
from robopose.ui.chrome import apply as chrome
from robopose.ui.chrome.commands import CHROME_COMMANDS, ChromeCommand
from robopose.ui.commands import Command, EditorCommand
from robopose.ui.editor import aiming, clipboard_edit, editing, library, posing, session
from robopose.ui.editor.picking import target_at
from robopose.ui.effects import CaptureTarget
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.calibration_edit import apply_calibration
from robopose.ui.hardware.calibration_state import (
    CALIBRATION_COMMANDS,
    CALIBRATION_OUTCOMES,
    CalibrationCommand,
)
from robopose.ui.hardware.recording import keyed_recording
from robopose.ui.hardware.state import (
    HARDWARE_COMMANDS,
    HardwareCommand,
    HardwareState,
    SidePage,
)
from robopose.ui.state import EditorState, Entry, EntryPurpose, Question
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline import dope_commands as dk
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.commands import TIMELINE_COMMANDS, TimelineCommand
from robopose.ui.timeline.dope_edit import nearest
from robopose.ui.timeline.files import FILE_COMMANDS, FileCommand
from robopose.ui.timeline.sheet_sync import settle_sheet
from robopose.ui.timeline.state import Focus, TimelineQuestion, TimelineState, rebase

if TYPE_CHECKING:  # typing_extensions ships with mypy; nothing needs it at run time
    from typing_extensions import TypeIs

TIMELINE_ENTRIES = frozenset({EntryPurpose.KEY_HOLD, EntryPurpose.ANIMATION_OPEN,
                              EntryPurpose.ANIMATION_SAVE_AS, EntryPurpose.RENDER_FOLDER,
                              EntryPurpose.MARKER_NAME})
TIMELINE_QUESTIONS = {TimelineQuestion.DISCARD_FOR_OPEN: Question.DISCARD_ANIMATION_OPEN,
                      TimelineQuestion.DISCARD_FOR_NEW: Question.DISCARD_ANIMATION_NEW}
_ASKED_BY_TIMELINE = frozenset(TIMELINE_QUESTIONS.values())

# While a question or a text entry is open, only these reach the state: the prompt's own
# commands, a stop, and what time and the runner bring.
MODAL = (c.Answer, c.SaveAndQuit, c.Cancel, c.EntryInput, c.EntryBackspace, c.EntryCommit, c.Resize, c.Tick,
         c.Saved, c.Failed, c.Motion, c.HardwareReport, c.CapturedPose, c.Copied, hs.Stop, tc.Advance,
         tf.Opened, tf.SavedAnimation, tf.FileFailed, tf.RenderProgress, *CALIBRATION_OUTCOMES)
_UNDO_STEPS = (c.Undo, c.Redo, tc.TimelineUndo, tc.TimelineRedo)
_PANEL_COMMANDS = TIMELINE_COMMANDS + FILE_COMMANDS


def apply(state: EditorState, command: Command) -> EditorState:
    """The state after ``command``. Never raises for user mistakes: they become a message."""
    if (state.question is not None or state.entry is not None) and not isinstance(command, MODAL):
        return state
    if isinstance(command, (c.Cancel, hs.Stop)):  # Esc closes an open menu as it stops
        state = chrome.close_popups(state)
    if _for_the_timeline(command):
        out = on_timeline(state, te.apply_timeline(state.timeline, command))
    elif isinstance(command, hs.Stop):
        playback = replace(state.timeline.playback, playing=False)
        out = replace(state, hardware=hs.apply_hardware(state.hardware, command),
                      timeline=replace(state.timeline, playback=playback),
                      message="STOP: the arm holds where it is")
    elif _for_the_hardware(command):
        out = replace(state, hardware=hs.apply_hardware(state.hardware, command))
    elif _for_calibration(command):
        out = apply_calibration(state, command)
    elif _for_the_chrome(command):
        out = chrome.apply_chrome(state, command)
    else:
        out = _editor(state, command)
    return _settled(state, out, command)


def _for_the_timeline(command: Command) -> TypeIs[TimelineCommand | FileCommand]:
    return isinstance(command, _PANEL_COMMANDS)


def _for_the_hardware(command: Command) -> TypeIs[HardwareCommand]:
    return isinstance(command, HARDWARE_COMMANDS)


def _for_the_chrome(command: Command) -> TypeIs[ChromeCommand]:
    return isinstance(command, CHROME_COMMANDS)


def _for_calibration(command: Command) -> TypeIs[CalibrationCommand]:
    return isinstance(command, CALIBRATION_COMMANDS)


def _settled(before: EditorState, after: EditorState, command: Command) -> EditorState:
    """What follows every command: the undo focus, the animation over a new structure, and the
    panels' effects gathered into the one queue."""
    after = settle_sheet(after, command)  # the dope sheet's room in the window and its focus
    if after.history.undo != before.history.undo:
        after = replace(after, focus=Focus.EDITOR)
    elif ((after.timeline.undo != before.timeline.undo
           or after.timeline.redo != before.timeline.redo)
          and not isinstance(command, _UNDO_STEPS)):
        after = replace(after, focus=Focus.TIMELINE)
    if after.doc.arm is not after.timeline.arm and after.doc.arm != after.timeline.arm:
        after = replace(after, timeline=rebase(after.timeline, after.doc.arm))
    if isinstance(command, tf.Opened) and after.timeline.animation is not before.timeline.animation:
        after = session.frame_animation(after)  # the whole motion in view, as a new arm is
    if after.doc.pose != before.doc.pose or after.doc.targets != before.doc.targets:
        # the residuals are those of the pose shown, however it moved (a solve's verdict stays)
        after = replace(after, solver=posing.measured(after, after.solver is not before.solver))
    ts, h = after.timeline, after.hardware
    if ts.effects or h.effects:
        after = replace(after, effects=(*after.effects, *ts.effects, *h.effects),
                        timeline=replace(ts, effects=()), hardware=replace(h, effects=()))
    if after.quit_after_save:  # quit once the saves asked for landed; a failed one stops it
        if isinstance(command, (c.Failed, tf.FileFailed, c.Cancel)):
            after = replace(after, quit_after_save=False, message=f"{after.message}; not quitting")
        elif not after.dirty and not after.timeline.dirty:
            after = session.request_quit(replace(after, quit_after_save=False))
    return after


def _save_and_quit(s: EditorState) -> EditorState:
    """Save what is unsaved (the arm, the animation), and quit when both saves have landed."""
    s = replace(s, question=None)
    if s.timeline.dirty and s.timeline.path is None:
        return replace(s, message="the animation has no file yet: save it as (Ctrl+Shift+E), "
                                  "then quit")
    if s.dirty and s.path is None:
        return replace(s, message="no file to save the arm to; not quitting")
    out = replace(s, quit_after_save=True, message="saving, then quitting")
    if s.dirty:
        out = session.save(out)
    if s.timeline.dirty:
        out = on_timeline(out, te.apply_timeline(out.timeline, tf.SaveAnimation()))
    return out


def on_timeline(state: EditorState, ts: TimelineState) -> EditorState:
    """``state`` with timeline ``ts``: its message and question shown, and the pose on screen
    following a moved playhead."""
    before = state.timeline
    out = replace(state, timeline=ts)
    if ts.message and ts.message != before.message:
        out = replace(out, message=ts.message)
    if ts.question is not None and before.question is None:
        out = replace(out, question=TIMELINE_QUESTIONS[ts.question])
    moved = ts.playhead != before.playhead or ts.animation != before.animation
    if moved and (ts.drag is not None or ts.playback.playing or ts.playhead != before.playhead):
        pose = ts.pose_at_playhead()
        if pose is not None:
            out = replace(out, doc=replace(out.doc, pose=pose.clip(out.tree)))
    return out


# -- the editor's commands -------------------------------------------------------------------


def _editor(s: EditorState, command: EditorCommand) -> EditorState:
    match command:
        case c.Press(x, y, button, shift):
            if not s.layout.in_viewport(x, y):
                return s
            return posing.press(s, x, y, button is not c.Button.LEFT or shift)
        case c.Motion(x, y):
            return chrome.pointed(posing.motion(s, x, y), x, y)
        case c.Release():
            return posing.release(s)
        case c.DoubleClick(x, y, button):
            return _double_click(s, x, y, button)
        case c.Wheel(x, y, steps):
            return session.zoom(s, x, y, steps)
        case c.SelectJoint(offset):
            return posing.select_joint(s, offset)
        case c.Nudge(steps, large):
            return posing.nudge(s, steps, large)
        case c.SetJoint(name, value):
            return posing.set_joint(s, name, value)
        case c.SolveStep():
            return posing.solve_step(s)
        case c.SolveFull():
            return posing.solve_full(s)
        case c.ToggleAvoidance():
            return posing.toggle_avoidance(s)
        case c.RemoveSelectedTarget():
            return posing.remove_target(s, s.selected_target)
        case c.CycleTargetEffector(offset):
            return posing.cycle_target_effector(s, offset)
        case c.ScaleWeight(factor):
            return posing.scale_weight(s, factor)
        case c.AimTarget(preset):
            return aiming.aim_target(s, preset)
        case c.SetView(preset):
            return session.set_view(s, preset)
        case c.FitView():
            return session.fit_view(s)
        case c.Resize(width, height):
            return session.resize(s, width, height)
        case c.BeginEntry(purpose):
            if purpose in TIMELINE_ENTRIES:
                return replace(s, entry=timeline_entry(s.timeline, purpose))
            return editing.begin_entry(s, purpose)
        case c.EntryInput(text):
            return editing.entry_input(s, text)
        case c.EntryBackspace():
            return editing.entry_backspace(s)
        case c.EntryCommit():
            if s.entry is not None and s.entry.purpose in TIMELINE_ENTRIES:
                return commit_timeline_entry(s, s.entry)
            return editing.entry_commit(s)
        case c.Answer(yes):
            return _answer(s, yes)
        case c.Cancel():
            return _answer(s, False) if s.question in _ASKED_BY_TIMELINE else session.cancel(s)
        case c.Undo() | c.Redo():
            return _undo_step(s, isinstance(command, c.Undo))
        case c.ToggleHelp():
            return session.toggle_help(s)
        case c.RequestQuit():
            if s.timeline.dirty and not s.dirty:
                return replace(s, question=Question.QUIT)
            return session.request_quit(s)
        case c.SaveAndQuit():
            return _save_and_quit(s)
        case c.Save():
            return session.save(s)
        case c.Saved(doc):
            return session.saved(s, doc)
        case c.Failed(message):
            return session.failed(s, message)
        case c.Tick(now):
            return chrome.ticked(session.tick(s, now), now)
        case c.OfferRestore(doc, animation):
            return session.offer_restore(s, doc, animation)
        case c.LibrarySelect(offset):
            return editing.library_select(s, offset)
        case c.LibraryApply():
            return editing.library_apply(s)
        case c.LibraryDelete():
            return editing.library_delete(s)
        case c.MirrorPose():
            return editing.mirror_pose(s)
        case c.AddChildJoint():
            return editing.add_child_joint(s)
        case c.RemoveSelectedJoint():
            return editing.ask_remove_joint(s)
        case c.CycleKind():
            return editing.cycle_kind(s)
        case c.CopyPose():
            return clipboard_edit.copy_pose(s)
        case c.Copied(what, shared):
            return clipboard_edit.copied(s, what, shared)
        case c.PastePose():
            return clipboard_edit.request_paste(s)
        case c.Pasted(text):
            return clipboard_edit.paste_pose(s, text)
    return _bridge(s, command)


def _bridge(s: EditorState, command: EditorCommand) -> EditorState:
    """Panel commands that need what only the editor's state knows (its pose, library,
    selected joint), and what the runner reports."""
    match command:
        case c.KeyFromPose():
            return on_timeline(s, te.apply_timeline(s.timeline, tc.AddKey(s.doc.pose)))
        case c.KeyFromLibrary():
            entry = library.selected(s)
            if entry is None:
                return replace(s, message="the pose library is empty (P saves the current pose)")
            # an animation's own pose is keyed by its name, a config pose as the values it has
            pose = entry.values if entry.home is library.Home.ANIMATION else entry.over(s.doc.pose)
            return on_timeline(s, te.apply_timeline(s.timeline, tc.AddLibraryKey(entry.name, pose)))
        case c.TeachSelected(every):
            joints = None if every or s.selected is None else (s.selected,)
            return replace(s, hardware=hs.apply_hardware(s.hardware, hs.Teach(joints)))
        case c.TorqueSelected():
            return replace(s, hardware=_torque_selected(s.hardware, s.selected))
        case c.ToggleSidePage():
            return replace(s, side=SidePage.HARDWARE if s.side is SidePage.POSE
                           else SidePage.POSE)
        case c.HardwareReport(hardware):
            out = replace(s, hardware=hardware)
            if hardware.message and hardware.message != s.hardware.message:
                out = replace(out, message=hardware.message)
            if hardware.recorded is not None:  # a recording ended: its keys onto the timeline
                out = on_timeline(replace(out, hardware=replace(hardware, recorded=None)),
                                  keyed_recording(out.timeline, hardware.recorded,
                                                  hardware.record_tolerance))
            if hardware.play_time is not None and hardware.play_time != s.hardware.play_time:
                out = on_timeline(out, follow_the_bus(out.timeline, hardware.play_time))
                shown = out.timeline.pose_at_playhead()  # also at 0 s, where the playhead waited
                if shown is not None:
                    out = replace(out, doc=replace(out.doc, pose=shown.clip(out.tree)))
            return out
        case c.CapturedPose(pose, target):
            if target is CaptureTarget.KEY:
                return on_timeline(s, te.apply_timeline(s.timeline, tc.AddKey(pose)))
            names = {n for n, _ in s.library}
            name = next(f"captured_{k}" for k in range(1, len(names) + 2)
                        if f"captured_{k}" not in names)
            return editing.save_pose(replace(s, doc=replace(s.doc, pose=pose)), name)
    raise TypeError(f"not an editor command: {command!r}")


def follow_the_bus(ts: TimelineState, t: float) -> TimelineState:
    """``ts`` with the playhead where the driver is, ``t`` [s] into the animation it plays on
    the bus (a loop wraps), so the screen shows what the arm is commanded."""
    duration = ts.duration
    if duration > 0 and t > duration:
        t = math.fmod(t, duration) if ts.repeats else duration
    return replace(ts, playhead=max(0.0, t))


def _double_click(s: EditorState, x: float, y: float, button: c.Button) -> EditorState:
    if not s.layout.in_viewport(x, y):
        return s
    s = posing.release(s)
    if button is c.Button.LEFT:
        return posing.add_target(s, x, y)
    if button is c.Button.RIGHT:
        return posing.remove_target(s, target_at(s.camera, s.doc, x, y))
    return s


def _torque_selected(h: HardwareState, joint: str | None) -> HardwareState:
    if joint is None:
        return replace(h, message="select a joint first")
    return hs.apply_hardware(h, hs.SetTorque(not h.torque_of(joint), (joint,)))


def _answer(s: EditorState, yes: bool) -> EditorState:
    if s.question in _ASKED_BY_TIMELINE:
        s = replace(s, question=None)
        return on_timeline(s, te.apply_timeline(s.timeline, tf.TimelineAnswer(yes)))
    return session.answer(s, yes)


def _undo_step(s: EditorState, undo: bool) -> EditorState:
    """Undo or redo on the part edited last: the timeline when it has the focus and a step to
    take, else the editor."""
    ts = s.timeline
    if s.focus is Focus.TIMELINE and (ts.undo if undo else ts.redo):
        step = tc.TimelineUndo() if undo else tc.TimelineRedo()
        return on_timeline(s, te.apply_timeline(ts, step))
    return session.undo(s) if undo else session.redo(s)


# -- the timeline's typed entries ------------------------------------------------------------


def timeline_entry(ts: TimelineState, purpose: EntryPurpose) -> Entry:
    """The typed-entry prompt for ``purpose``, prefilled with what is likely wanted."""
    if purpose is EntryPurpose.KEY_HOLD:
        index = ts.selected
        text = f"{ts.timeline[index].hold:g}" if index is not None else "0"
    elif purpose is EntryPurpose.ANIMATION_OPEN:
        text = str(ts.recent[0]) if ts.recent else ""
    elif purpose is EntryPurpose.ANIMATION_SAVE_AS:
        text = str(ts.path) if ts.path is not None else str(Path.cwd() / "animation.yaml")
    elif purpose is EntryPurpose.MARKER_NAME:
        marker = nearest(ts)
        text = marker.name if marker is not None else ""
    else:
        stem = ts.path.stem if ts.path is not None else "animation"
        text = str(Path.cwd() / f"{stem}_frames")
    return Entry(purpose, text)


def commit_timeline_entry(state: EditorState, entry: Entry) -> EditorState:
    """The typed ``entry`` (one of :data:`TIMELINE_ENTRIES`) applied to the timeline."""
    state = replace(state, entry=None)
    text = entry.text.strip()
    command: tc.SetHold | tf.OpenFile | tf.SaveAnimationAs | tf.RenderFrames | dk.RenameMarker
    if entry.purpose is EntryPurpose.MARKER_NAME:
        command = dk.RenameMarker(text)
    elif entry.purpose is EntryPurpose.KEY_HOLD:
        try:
            command = tc.SetHold(float(text))
        except ValueError:
            return replace(state, message=f"a hold is a number of seconds, got {text!r}")
    elif not text:
        return replace(state, message="no file name given")
    elif entry.purpose is EntryPurpose.ANIMATION_OPEN:
        command = tf.OpenFile(Path(text).expanduser())
    elif entry.purpose is EntryPurpose.ANIMATION_SAVE_AS:
        command = tf.SaveAnimationAs(Path(text).expanduser())
    else:
        command = tf.RenderFrames(Path(text).expanduser())
    return on_timeline(state, te.apply_timeline(state.timeline, command))
