"""The arm is framed below the menu bar and toolbar drawn over the 3D view's top, whatever
the window's size and the view preset."""

import pytest

from robopose.ui.chrome.layout import bar_rect, tool_rects
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.draw.geometry import reach_points
from robopose.ui.editor.session import fit_view, set_view
from robopose.ui.state import CHROME_HEIGHT, Layout, initial_state

from .timeline_support import omx_arm


def test_the_chrome_fits_in_the_strip_the_framing_leaves_free():
    state = initial_state(omx_arm())
    rows = [bar_rect(state), *tool_rects(state)]
    assert max(y + h for _, y, _, h in rows) <= CHROME_HEIGHT


@pytest.mark.parametrize("size", [(1280, 800), (1024, 640), (1920, 1080)])
@pytest.mark.parametrize("preset", [None, ViewPreset.FRONT, ViewPreset.TOP, ViewPreset.SIDE,
                                    ViewPreset.PERSPECTIVE])
def test_the_framed_arm_sits_under_the_toolbar_and_inside_the_view(size, preset):
    arm = omx_arm()
    state = initial_state(arm, layout=Layout(*size))
    state = fit_view(state) if preset is None else set_view(state, preset)
    _, _, vw, vh = state.layout.viewport
    for name in ("home", "rest"):
        screen = state.camera.project(reach_points(arm.tree, [arm.named_pose(name)]))
        assert screen[:, 1].min() >= CHROME_HEIGHT
        assert screen[:, 1].max() <= vh and screen[:, 0].min() >= 0 and screen[:, 0].max() <= vw
