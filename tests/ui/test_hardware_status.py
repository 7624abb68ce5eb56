"""Servo health for the hardware panel, read from sim:// servos of each family."""

import pytest

from robopose.drivers import ArmLink, DynamixelBus
from robopose.ui.hardware.status import HEALTH, _load_value, initial_rows, read_health

from .timeline_support import SimPorts, omx_arm


@pytest.fixture
def ports():
    return SimPorts(omx_arm())


@pytest.fixture
def link(ports):
    arm = omx_arm()
    lease = ports("sim://")
    link = ArmLink(arm, DynamixelBus(lease.url, arm.bus.baudrate, arm.bus.protocol,
                                     latency_timer_ms=0.5)).connect()
    yield link
    link.close()
    lease.release()


def test_rows_start_empty_and_fill_from_the_servo(link):
    rows = initial_rows(link)
    assert [r.id for r in rows] == [11, 12, 13, 14, 15] and rows[0].temperature is None
    row = read_health(link, 0, rows[0])
    assert row.temperature is not None and row.load is not None and row.load_unit == "mA"
    assert row.errors == () and row.torque is False


def test_the_ax_load_register_is_sign_and_magnitude():
    items = HEALTH["AX-12A"]
    assert _load_value(items, 0x400 | 100) == pytest.approx(-10.0)
    assert _load_value(items, 250) == pytest.approx(25.0)
    assert _load_value(HEALTH["XL430-W250"], -30) == pytest.approx(-3.0)


def test_a_silent_servo_keeps_its_figures_and_says_so(link, ports):
    row = read_health(link, 0, initial_rows(link)[0])
    link.bus.retries = 0
    ports.bus.mute(11)
    silent = read_health(link, 0, row)
    assert silent.errors == ("no reply",) and silent.temperature == row.temperature
