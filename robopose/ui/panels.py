"""The editor window's panels, in drawing order (input goes to them in the reverse order, so
the topmost panel answers first), and the help overlay that lists all their keys."""

from __future__ import annotations

from robopose.ui.chrome.panel import MenuBar, Toolbar
from robopose.ui.dialogs import Dialogs
from robopose.ui.editor.panel import PosePage, StatusBar, Viewport
from robopose.ui.hardware.panel import HardwarePage, StopOverlay
from robopose.ui.panel import Help, Panel
from robopose.ui.timeline.dope_panel import DopeSheet
from robopose.ui.timeline.panel import TimelineStrip

_PARTS: tuple[Panel, ...] = (Viewport(), PosePage(), HardwarePage(), TimelineStrip(),
                             DopeSheet(), StatusBar())
HELP: Help = tuple(entry for panel in (*_PARTS, Toolbar(), MenuBar(), Dialogs())
                   for entry in panel.help)

# The menus and the toolbar run their keys through the panels that own them.
_KEYED: tuple[Panel, ...] = (*_PARTS, StopOverlay())
# The STOP button last: drawn over everything, first to see every key and click.
PANELS: tuple[Panel, ...] = (*_PARTS, Toolbar(_KEYED), MenuBar(_KEYED), Dialogs(HELP),
                             StopOverlay())
