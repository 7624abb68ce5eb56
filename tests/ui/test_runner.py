"""The runner carries out every kind of effect in the one union — files, rendering, the bus —
and feeds each outcome back as a command; without the part an effect needs it says so."""

from dataclasses import replace
from typing import get_args

import pytest

from robopose.cli.edit import ConfigStorage as Storage
from robopose.cli.edit_panels import AnimationFiles as Files
from robopose.config import load_arm
from robopose.motion import Animation, Timeline
from robopose.ui import effects as fx
from robopose.ui.clipboard import MemoryClipboard
from robopose.ui.draw.render import RenderSettings
from robopose.ui.editor import recovery
from robopose.ui.effects import CaptureTarget
from robopose.ui.hardware.calibration_state import CalibrationResult, CalStep
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import LinkStatus
from robopose.ui.runner import Runner
from robopose.ui.state import initial_state
from robopose.ui.timeline.files import read_recent

from .timeline_support import OMX_FILE, SimPorts, connector, omx_arm

FRAME = 1.0 / 60.0


def wave(arm):
    rest = arm.named_pose("rest")
    timeline = (Timeline(arm.tree).add_pose(0.0, rest)
                .add_pose(1.0, rest.replace({"joint1": 0.6})))
    return Animation(OMX_FILE, timeline)


@pytest.fixture
def state(tmp_path):
    s = initial_state(omx_arm(), path=tmp_path / "arm.yaml")
    return replace(s, recovery=tmp_path / ".arm.recovery.yaml")


def queue(state, *effects):
    return replace(state, effects=(*state.effects, *effects))


FILE_CASES = {}


def case(kind):
    def register(test):
        FILE_CASES[kind] = test
        return test

    return register


@case(fx.WriteArm)
def test_write_arm_saves_and_reports_saved(state, tmp_path):
    out = Runner(storage=Storage()).carry_out(queue(state, fx.WriteArm(state.doc.arm, state.path)))
    assert state.path.exists() and "saved" in out.message and out.saved == out.doc


@case(fx.WriteRecovery)
def test_write_recovery_writes_the_recovery_file(state):
    out = Runner(storage=Storage()).carry_out(queue(state, fx.WriteRecovery(state.recovery,
                                                                            state.doc)))
    assert out.effects == ()
    doc = recovery.decode(state.recovery.read_text(), Storage().parse_arm)
    assert doc.pose == state.doc.pose


@case(fx.DeleteRecovery)
def test_delete_recovery_removes_it(state):
    state.recovery.write_text("x")
    Runner().carry_out(queue(state, fx.DeleteRecovery(state.recovery)))
    assert not state.recovery.exists()


@case(fx.WriteAnimation)
def test_write_animation_and_read_it_back(state, tmp_path):
    runner = Runner(animations=Files())
    path = tmp_path / "wave.yaml"
    out = runner.carry_out(queue(state, fx.WriteAnimation(wave(state.doc.arm), path)))
    assert path.exists() and out.timeline.path == path and "saved" in out.message
    assert FILE_CASES[fx.ReadAnimation](state, path)


@case(fx.ReadAnimation)
def read_animation(state, path):
    out = Runner(animations=Files()).carry_out(queue(state, fx.ReadAnimation(path)))
    return out.timeline.path == path and len(out.timeline.timeline) == 2


@case(fx.WriteRecent)
def test_write_recent_writes_the_list(state, tmp_path):
    recent = (tmp_path / "a.yaml", tmp_path / "b.yaml")
    Runner().carry_out(queue(state, fx.WriteRecent(tmp_path / "recent.txt", recent)))
    assert read_recent(tmp_path / "recent.txt") == recent


@case(fx.CopyText)
def test_copy_text_puts_it_on_the_clipboard_and_says_so(state):
    clipboard = MemoryClipboard()
    out = Runner(clipboard=clipboard).carry_out(queue(state, fx.CopyText("{joint1: 0.5}", "pose")))
    assert clipboard.get() == "{joint1: 0.5}" and "copied the pose" in out.message


@case(fx.ReadClipboard)
def test_read_clipboard_brings_its_text_back_as_a_paste(state):
    clipboard = MemoryClipboard()
    clipboard.put("{joint1: 0.5}")
    out = Runner(clipboard=clipboard).carry_out(queue(state, fx.ReadClipboard()))
    assert out.doc.pose["joint1"] == 0.5 and "pasted a pose" in out.message


@case(fx.RenderAnimation)
def test_render_animation_writes_frames_over_the_frames(state, tmp_path):
    runner = Runner(render_settings=RenderSettings(fps=10, width=48, height=32))
    state = queue(state, fx.RenderAnimation(wave(state.doc.arm), tmp_path / "frames"))
    for k in range(8):
        state = runner.frame(state, k * FRAME)
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) == 11
    assert "rendered 11 frames" in state.message and state.timeline.render_progress is None


@case(fx.WriteCalibration)
def test_write_calibration_edits_the_config_and_loads_the_arm_again(tmp_path):
    path = tmp_path / "omx.yaml"
    path.write_text(OMX_FILE.read_text())
    arm = load_arm(path)
    s = initial_state(arm, path=path)
    result = CalibrationResult(((("servos", "joint1", "offset"), 0.25),),
                               ("joint1: offset 0 -> 0.25 rad",))
    out = Runner().carry_out(queue(s, fx.WriteCalibration(path, arm, result)))
    assert load_arm(path).servo("joint1").offset == 0.25 and out.doc.arm == load_arm(path)
    assert [line for line in path.read_text().splitlines() if "#" in line] == [
        line for line in OMX_FILE.read_text().splitlines() if "#" in line]
    assert "written into" in out.message and not out.dirty


def test_file_work_without_its_storage_says_so(state, tmp_path):
    out = Runner().carry_out(queue(state, fx.WriteArm(state.doc.arm, state.path)))
    assert out.message == "save failed: saving is not available here"
    out = Runner().carry_out(queue(state, fx.ReadAnimation(tmp_path / "a.yaml")))
    assert "open failed: animation files are not available here" in out.message
    out = Runner(animations=Files()).carry_out(
        queue(state, fx.WriteAnimation(wave(state.doc.arm), tmp_path / "no" / "a.yaml")))
    assert "save failed: no folder" in out.message and not (tmp_path / "no").exists()


def test_bus_work_without_a_session_says_so(state):
    out = Runner().frame(queue(state, fx.Connect("sim://")), 0.0)
    assert out.effects == () and "not available" in out.message


# -- the bus ---------------------------------------------------------------------------------


class Bus:
    """A runner with a hardware session on a simulated OpenMANIPULATOR-X in virtual time; a
    run on the bus goes inline, so it is over within the frame that starts it."""

    def __init__(self, state) -> None:
        self.ports = SimPorts(omx_arm())
        session = HardwareSession(omx_arm(), connector(self.ports),
                                  list_ports=lambda: ["/dev/ttyUSB3"], spawn=lambda work: work())
        self.runner = Runner(session)
        self.state = replace(state, timeline=replace(state.timeline,
                                                     animation=wave(state.doc.arm)))
        self.now = 0.0

    def frame(self, *effects):
        if self.ports.buses:
            self.ports.bus.advance_to(self.now)
        self.state = self.runner.frame(queue(self.state, *effects), self.now)
        self.now += FRAME
        return self.state


@pytest.fixture
def bus(state):
    b = Bus(state)
    yield b
    b.runner.close()


BUS_CASES = {}


def torque(bus, servo_id):
    return next(s for s in bus.ports.bus.servos if s.id == servo_id).get("Torque Enable")


def test_every_bus_effect(bus):
    state = bus.frame(fx.ListPorts())
    BUS_CASES[fx.ListPorts] = state.hardware.ports == ("sim://", "/dev/ttyUSB3")
    state = bus.frame(fx.Connect("sim://"))
    BUS_CASES[fx.Connect] = state.hardware.status is LinkStatus.CONNECTED
    state = bus.frame(fx.Torque(True, ("joint1",)))
    BUS_CASES[fx.Torque] = torque(bus, 11) == 1
    state = bus.frame(fx.Live(True))
    for _ in range(1200):
        if not state.hardware.settling:
            break
        state = bus.frame()
    BUS_CASES[fx.Live] = state.hardware.live and not state.hardware.settling
    state = bus.frame(fx.Hold())
    BUS_CASES[fx.Hold] = not state.hardware.live and "STOP" in state.message
    state = bus.frame(fx.ReleaseServos(("joint1",)))
    BUS_CASES[fx.ReleaseServos] = (state.hardware.taught == ("joint1",)
                                   and torque(bus, 11) == 0)
    bus.state = replace(state, timeline=replace(state.timeline, playhead=0.5))
    keys = len(state.timeline.timeline)
    state = bus.frame(fx.CaptureMeasured(CaptureTarget.KEY))
    BUS_CASES[fx.CaptureMeasured] = len(state.timeline.timeline) == keys + 1
    state = bus.frame(fx.RecordMotion(True))  # joint1 is limp: taught
    recording = state.hardware.recording
    for _ in range(5):
        state = bus.frame()
    state = bus.frame(fx.RecordMotion(False))
    BUS_CASES[fx.RecordMotion] = (recording and not state.hardware.recording
                                  and state.timeline.timeline.duration == pytest.approx(5 * FRAME, abs=1e-5)
                                  and "joint keys" in state.message)
    state = bus.frame(fx.Calibrate(fx.CalibrationAction.BEGIN))
    began = state.hardware.calibration.step is CalStep.ZERO and torque(bus, 11) == 0
    state = bus.frame(fx.Calibrate(fx.CalibrationAction.CANCEL))
    BUS_CASES[fx.Calibrate] = began and not state.hardware.calibration.active
    state = bus.frame(fx.Disconnect())
    BUS_CASES[fx.Disconnect] = state.hardware.status is LinkStatus.DISCONNECTED
    assert all(BUS_CASES.values()), BUS_CASES


def test_playing_on_the_bus_moves_the_playhead_with_the_driver(bus):
    """Ctrl+B: the playhead and the arm on screen follow the driver's progress, and the servo
    table shows the measured positions."""
    bus.frame(fx.Connect("sim://"))
    state = bus.state
    assert state.timeline.playhead == 0.0
    state = bus.frame(fx.PlayOnServos())
    BUS_CASES[fx.PlayOnServos] = not state.hardware.playing and bool(state.hardware.stats)
    assert state.hardware.play_time == pytest.approx(1.0, abs=0.02)
    assert state.timeline.playhead == pytest.approx(1.0, abs=0.02)
    assert state.doc.pose == state.timeline.pose_at_playhead().clip(state.tree)
    assert all(r.position is not None for r in state.hardware.servos)
    assert BUS_CASES[fx.PlayOnServos]


def test_the_cases_cover_every_effect_kind():
    assert set(FILE_CASES) | {fx.ListPorts, fx.Connect, fx.Torque, fx.Live, fx.Hold,
                              fx.ReleaseServos, fx.CaptureMeasured, fx.Disconnect, fx.RecordMotion,
                              fx.PlayOnServos, fx.Calibrate} == set(get_args(fx.Effect))
