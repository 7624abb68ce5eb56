"""Session logic of the editor: view, undo/redo, saving, autosave, questions, quitting."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from robopose.model import Pose
from robopose.motion import Animation
from robopose.ui import effects as fx
from robopose.ui.document import Document
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.editor import editing, posing
from robopose.ui.state import EditorState, Question, SolverStatus, framed
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.played import played_samples
from robopose.ui.timeline.state import rebase

AUTOSAVE_PERIOD = 10.0  # [s] between recovery-file writes while there are unsaved edits
ZOOM_PER_STEP = 1.15


# -- view ------------------------------------------------------------------------------------


def set_view(state: EditorState, preset: ViewPreset) -> EditorState:
    camera = framed(state.camera.with_view(preset), state.tree, [state.doc.pose],
                    [t.position for t in state.doc.targets])
    return replace(state, camera=camera, message=f"{preset.value} view")


def fit_view(state: EditorState) -> EditorState:
    camera = framed(state.camera, state.tree, [state.doc.pose],
                    [t.position for t in state.doc.targets])
    return replace(state, camera=camera)


def frame_animation(state: EditorState, samples: int = 32) -> EditorState:
    """The camera zoomed to show the arm all through the animation on the timeline (at
    ``samples`` + 1 evenly spaced times) and the targets."""
    animation = state.timeline.animation
    if len(animation.timeline) == 0:
        return state
    times = animation.duration * np.arange(samples + 1) / samples
    poses = [Pose(state.tree.names, q, tree=state.tree).clip(state.tree)
             for q in played_samples(animation, times)]
    camera = framed(state.camera, state.tree, poses, [t.position for t in state.doc.targets])
    return replace(state, camera=camera)


def zoom(state: EditorState, x: float, y: float, steps: float) -> EditorState:
    if not state.layout.in_viewport(x, y):
        return state
    return replace(state, camera=state.camera.zoom(ZOOM_PER_STEP**steps, about=(x, y)))


def resize(state: EditorState, width: int, height: int) -> EditorState:
    layout = replace(state.layout, width=int(width), height=int(height))
    _, _, vw, vh = layout.viewport
    old_w, old_h = state.camera.width, state.camera.height
    camera = state.camera.resized(vw, vh)
    # Keep the same part of the world in view: scale with the viewport's smaller side.
    camera = camera.zoom(min(vw, vh) / max(min(old_w, old_h), 1))
    return replace(state, layout=layout, camera=camera)


# -- history ---------------------------------------------------------------------------------


def _settle(state: EditorState, doc: Document) -> EditorState:
    """``doc`` in force; selections that no longer exist are dropped."""
    tree = doc.arm.tree
    selected = state.selected if state.selected in tree else None
    target = state.selected_target if doc.target(state.selected_target or "") else None
    errors = tuple((n, e) for n, e in state.solver.errors if doc.target(n) is not None)
    library_index = min(state.library_index, max(len(doc.arm.poses) - 1, 0))
    return replace(state, doc=doc, selected=selected, selected_target=target,
                   solver=replace(state.solver, errors=errors), library_index=library_index,
                   drag=None)


def undo(state: EditorState) -> EditorState:
    h = state.history
    if not h.undo:
        return replace(state, message="nothing to undo")
    out = _settle(state, h.undo[-1])
    return replace(out, history=replace(h, undo=h.undo[:-1], redo=(*h.redo, state.doc)),
                   message="undone")


def redo(state: EditorState) -> EditorState:
    h = state.history
    if not h.redo:
        return replace(state, message="nothing to redo")
    out = _settle(state, h.redo[-1])
    return replace(out, history=replace(h, undo=(*h.undo, state.doc), redo=h.redo[:-1]),
                   message="redone")


# -- files -----------------------------------------------------------------------------------


def save(state: EditorState) -> EditorState:
    if state.path is None:
        return replace(state, message="no file to save to")
    effect = fx.WriteArm(state.doc.arm, state.path)
    return replace(state, effects=(*state.effects, effect), message=f"saving {state.path} ...")


def saved(state: EditorState, doc: Document) -> EditorState:
    """The app wrote ``doc.arm``; it is the new saved state, and the recovery file goes (unless
    the animation is still unsaved: then it is rewritten at the next tick)."""
    doc = replace(state.doc, arm=doc.arm)
    out = replace(state, doc=doc, saved=doc, path=doc.arm.source or state.path,
                  message=f"saved {doc.arm.source or state.path}")
    if state.recovery is not None:
        if unsaved_animation(out) is not None:
            return replace(out, last_autosave=-math.inf)
        out = replace(out, effects=(*out.effects, fx.DeleteRecovery(state.recovery)),
                      recovery_written=False)
    return out


def failed(state: EditorState, message: str) -> EditorState:
    return replace(state, message=message)


def unsaved_animation(state: EditorState) -> Animation | None:
    """The animation on the timeline when it has unsaved edits (``source``: its file, if any)."""
    ts = state.timeline
    if not ts.dirty:
        return None
    return replace(ts.animation, source=ts.path)


def tick(state: EditorState, now: float) -> EditorState:
    """Autosave to the recovery file when there is unsaved work (the document, or the
    animation) and the period has passed; never in the middle of a drag. Once everything is
    saved (the arm and the animation, each its own way), a recovery file written earlier goes."""
    if state.recovery is None or now - state.last_autosave < AUTOSAVE_PERIOD:
        return state
    animation = unsaved_animation(state)
    dragging = state.drag is not None or state.timeline.drag is not None
    if dragging:
        return replace(state, last_autosave=now)
    if state.doc == state.saved and animation is None:
        if not state.recovery_written:
            return replace(state, last_autosave=now)
        effect: fx.Effect = fx.DeleteRecovery(state.recovery)
        return replace(state, effects=(*state.effects, effect), last_autosave=now,
                       recovery_written=False)
    effect = fx.WriteRecovery(state.recovery, state.doc, animation)
    return replace(state, effects=(*state.effects, effect), last_autosave=now,
                   recovery_written=True)


def offer_restore(state: EditorState, doc: Document,
                  animation: Animation | None = None) -> EditorState:
    return replace(state, pending_restore=doc, pending_animation=animation,
                   question=Question.RESTORE)


# -- questions and quitting ------------------------------------------------------------------


def request_quit(state: EditorState) -> EditorState:
    if state.dirty:
        return replace(state, question=Question.QUIT)
    return _quit(state)


def _quit(state: EditorState) -> EditorState:
    effects = state.effects
    if state.recovery is not None:
        effects = (*effects, fx.DeleteRecovery(state.recovery))
    return replace(state, quit=True, effects=effects)


def answer(state: EditorState, yes: bool) -> EditorState:
    question = state.question
    if question is None:
        return state
    state = replace(state, question=None)
    if question is Question.QUIT:
        return _quit(state) if yes else replace(state, message="quit cancelled")
    if question is Question.RESTORE:
        doc, animation = state.pending_restore, state.pending_animation
        state = replace(state, pending_restore=None, pending_animation=None)
        if yes and doc is not None:
            out = posing.commit(state, doc, "restored the unsaved work")
            out = replace(_settle(out, doc), solver=SolverStatus())
            if animation is not None:
                ts = tf.restored(rebase(out.timeline, doc.arm), animation)
                out = replace(out, timeline=ts, message="restored the unsaved work and "
                              "the unsaved animation")
            return out
        if state.recovery is not None:
            return replace(state, effects=(*state.effects,
                                           fx.DeleteRecovery(state.recovery)))
        return state
    if question is Question.REMOVE_JOINT:
        return editing.remove_joint(state) if yes else state
    if question is Question.DELETE_POSE:
        return editing.delete_pose(state) if yes else state
    return state


def cancel(state: EditorState) -> EditorState:
    """Escape closes what is open: a question (as 'no'), an entry, a drag, the help."""
    if state.question is not None:
        return answer(state, False)
    if state.entry is not None:
        return replace(state, entry=None, message="cancelled")
    if state.drag is not None:
        return posing.cancel_drag(state)
    if state.help:
        return replace(state, help=False)
    return replace(state, selected_target=None)


def toggle_help(state: EditorState) -> EditorState:
    return replace(state, help=not state.help)
