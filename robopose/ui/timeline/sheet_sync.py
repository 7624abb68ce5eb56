"""What the dope sheet asks of the editor after every command: room in the window while it is
shown (the 3D view gives it up, its camera resized as for a window resize), and the keyboard
focus handed back to the pose when the 3D view or the strip is clicked."""

from __future__ import annotations

from dataclasses import replace

from robopose.ui import commands as c
from robopose.ui.commands import Command
from robopose.ui.editor import session
from robopose.ui.state import STATUS_HEIGHT, EditorState
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline.dope_layout import SHEET_HEIGHT

_ELSEWHERE = (c.Press, c.DoubleClick, tc.StripPress)  # clicks that take the focus away


def sheet_height(state: EditorState) -> int:
    """The sheet's height [px] for ``state``: :data:`SHEET_HEIGHT`, at most half of what the
    status bar and the strip leave; 0 while hidden."""
    if not state.timeline.sheet_shown:
        return 0
    lay = state.layout
    return max(0, min(SHEET_HEIGHT, (lay.height - STATUS_HEIGHT - lay.timeline_height) // 2))


def settle_sheet(state: EditorState, command: Command) -> EditorState:
    """``state`` with the window laid out for the sheet and its focus kept right."""
    ts = state.timeline
    if ts.sheet.focused and isinstance(command, _ELSEWHERE):
        state = replace(state, timeline=replace(ts, sheet=replace(ts.sheet, focused=False)))
    height = sheet_height(state)
    if height != state.layout.sheet_height:
        lay = state.layout
        state = session.resize(replace(state, layout=replace(lay, sheet_height=height)),
                               lay.width, lay.height)
    return state
