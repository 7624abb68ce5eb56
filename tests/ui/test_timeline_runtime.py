"""The panels' per-frame work: playhead time, file effects, rendering, captured poses."""

from dataclasses import replace

import pytest

from robopose.cli.edit_panels import AnimationFiles as Files
from robopose.ui import commands as c
from robopose.ui.draw.render import RenderSettings
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import CaptureTarget, LinkStatus
from robopose.ui.runner import Runner
from robopose.ui.spine import apply
from robopose.ui.state import initial_state
from robopose.ui.timeline import files as tf

from .timeline_support import SimPorts, connector, omx_arm


def keyed():
    state = apply(initial_state(omx_arm()), c.KeyFromPose())
    state = replace(state, timeline=replace(state.timeline, playhead=0.5))
    state = apply(state, c.KeyFromLibrary())
    return state


def test_playhead_advances_by_the_clock_and_the_pose_follows():
    from robopose.ui.timeline import edit as te

    runtime = Runner()
    state = apply(replace(keyed(), timeline=replace(keyed().timeline, playhead=0.0)),
                  te.TogglePlay())
    for now in (10.0, 10.1, 10.2):
        state = runtime.frame(state, now)
    assert state.timeline.playhead == pytest.approx(0.2)
    assert state.doc.pose == state.timeline.timeline.sample(0.2).clip(state.tree)


def test_save_and_render_happen_in_the_frames(tmp_path):
    runtime = Runner(animations=Files(), render_settings=RenderSettings(fps=10, width=48,
                                                                            height=32))
    state = apply(keyed(), tf.SaveAnimationAs(tmp_path / "a.yaml"))
    state = runtime.frame(state, 0.0)
    assert (tmp_path / "a.yaml").exists() and not state.timeline.dirty
    state = apply(state, tf.RenderFrames(tmp_path / "frames"))
    progress = []
    for k in range(10):
        state = runtime.frame(state, 0.1 * k)
        progress.append(state.timeline.render_progress)
    assert progress[0] == (2, 6) and progress[-1] is None
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) == 6
    assert "rendered 6 frames" in state.timeline.message


def test_captured_pose_lands_as_a_key_or_in_the_library():
    arm = omx_arm()
    ports = SimPorts(arm, joint1=0.4)
    runtime = Runner(HardwareSession(arm, connector(ports, clock=None)))
    state = keyed()
    state = apply(state, hs.ToggleConnect())
    state = runtime.frame(state, 0.0)
    assert state.hardware.status is LinkStatus.CONNECTED
    state = replace(state, timeline=replace(state.timeline, playhead=2.0))
    state = runtime.frame(apply(state, hs.Capture(CaptureTarget.KEY)), 0.1)
    assert len(state.timeline.timeline) == 3
    assert state.timeline.timeline.sample(2.0)["joint1"] == pytest.approx(0.4, abs=0.01)
    state = runtime.frame(apply(state, hs.Capture(CaptureTarget.LIBRARY)), 0.2)
    assert state.library[-1][0] == "captured_1"
    assert state.library[-1][1]["joint1"] == pytest.approx(0.4, abs=0.01)
    runtime.close()
