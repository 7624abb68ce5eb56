"""Copy and paste of poses in the editor, on the spine: copying queues the text for the
runner's clipboard, pasting asks the runner to read it and applies what comes back. No pygame."""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import RoboposeError
from robopose.ui import effects as fx
from robopose.ui.editor import posing
from robopose.ui.editor.pose_text import format_pose, parse_pose
from robopose.ui.state import EditorState


def copy_pose(state: EditorState) -> EditorState:
    """Queue the pose on screen for the clipboard."""
    text = format_pose(state.tree, state.doc.pose)
    return replace(state, effects=(*state.effects, fx.CopyText(text, "pose")))


def copied(state: EditorState, what: str, shared: bool) -> EditorState:
    where = "" if shared else " (this editor's own clipboard: the system's is not available)"
    return replace(state, message=f"copied the {what}{where}; Ctrl+V pastes it")


def request_paste(state: EditorState) -> EditorState:
    """Ask the runner for the clipboard's text (it comes back as ``Pasted``)."""
    return replace(state, effects=(*state.effects, fx.ReadClipboard()))


def paste_pose(state: EditorState, text: str | None) -> EditorState:
    """The clipboard's pose on the arm, as one undo step; what is wrong with it, otherwise."""
    if text is None or not text.strip():
        return replace(state, message="nothing to paste: the clipboard holds no text")
    try:
        pose, note = parse_pose(text, state.tree, state.doc.pose)
    except RoboposeError as exc:
        return replace(state, message=f"not pasted: {exc}")
    return posing.commit(state, replace(state.doc, pose=pose), f"pasted a pose: {note}")
