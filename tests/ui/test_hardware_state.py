"""Hardware panel commands on states: they queue bus effects, never do I/O; stop is immediate."""

from robopose.ui import effects as fx
from robopose.ui.hardware import state as hs
from robopose.ui.hardware.state import (
    HardwareState,
    LinkStatus,
    apply_hardware,
    in_rect,
    stop_button_rect,
)

CONNECTED = HardwareState(status=LinkStatus.CONNECTED, ports=("sim://", "/dev/ttyUSB0"))


def test_connect_and_disconnect_queue_requests():
    state = apply_hardware(HardwareState(fault="old"), hs.ToggleConnect())
    assert state.effects == (fx.Connect("sim://"),)
    assert state.fault is None
    state = apply_hardware(CONNECTED, hs.ToggleConnect())
    assert state.effects[-1] == fx.Disconnect()


def test_ports_cycle_only_while_disconnected():
    state = HardwareState(ports=("sim://", "/dev/ttyUSB0"))
    assert apply_hardware(state, hs.SelectPort(1)).port == "/dev/ttyUSB0"
    assert apply_hardware(state, hs.SelectPort(-1)).port == "/dev/ttyUSB0"
    assert apply_hardware(CONNECTED, hs.SelectPort(1)).port == "sim://"


def test_live_toggles_and_waits_for_bus_playback():
    on = apply_hardware(CONNECTED, hs.ToggleLive())
    assert on.effects == (fx.Live(True),) and not on.live  # session sets it
    live = HardwareState(status=LinkStatus.CONNECTED, live=True)
    off = apply_hardware(live, hs.ToggleLive())
    assert not off.live and off.effects == (fx.Live(False),)
    playing = HardwareState(status=LinkStatus.CONNECTED, playing=True)
    assert apply_hardware(playing, hs.ToggleLive()).effects == ()


def test_stop_ends_live_mode_in_the_state_at_once():
    live = HardwareState(status=LinkStatus.CONNECTED, live=True)
    stopped = apply_hardware(live, hs.Stop())
    assert not stopped.live and stopped.effects == (fx.Hold(),)
    # Even without a connection a stop is accepted (the session has nothing to hold then).
    assert apply_hardware(HardwareState(), hs.Stop()).effects == (fx.Hold(),)


def test_teach_and_play_leave_live_mode():
    live = HardwareState(status=LinkStatus.CONNECTED, live=True)
    assert not apply_hardware(live, hs.Teach(("joint1",))).live
    assert not apply_hardware(live, hs.PlayOnBus()).live


def test_stop_button_rect_sits_in_the_viewport_corner():
    rect = stop_button_rect((0, 0, 980, 622))
    assert rect[:2] == (10, 10) and in_rect(rect, 12, 12) and not in_rect(rect, 5, 5)
