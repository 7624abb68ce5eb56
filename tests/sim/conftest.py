"""Fixtures: dynamixel-sdk's own PortHandler opened on a ``sim://`` URL, plus ready-made buses."""

from __future__ import annotations

import itertools

import dynamixel_sdk as dxl
import pytest
import serial

import robopose.sim as sim

_names = itertools.count()


class SimPortHandler(dxl.PortHandler):
    """The SDK's PortHandler with ``setupPort`` opening the port through ``serial_for_url``.

    Everything else (timeouts, busy polling, clearPort before each write) is the SDK's own code.
    """

    def setupPort(self, cflag_baud):
        if self.is_open:
            self.closePort()
        self.ser = serial.serial_for_url(self.port_name, baudrate=self.baudrate, timeout=0)
        self.is_open = True
        self.ser.reset_input_buffer()
        self.tx_time_per_byte = (1000.0 / self.baudrate) * 10.0
        return True


@pytest.fixture
def connect():
    """``connect(bus, baudrate=1_000_000, protocol=2.0) -> (port, packet_handler)``."""
    opened = []

    def _connect(bus: sim.SimBus, baudrate: int = 1_000_000, protocol: float = 2.0):
        name = f"test{next(_names)}"
        sim.register(name, bus)
        port = SimPortHandler(f"sim://{name}")
        assert port.setBaudRate(baudrate)
        opened.append((name, port))
        return port, dxl.PacketHandler(protocol)

    yield _connect
    for name, port in opened:
        port.closePort()
        sim.unregister(name)


@pytest.fixture
def six_xl430() -> sim.SimBus:
    """Six XL430-W250 with IDs 1..6 at 1 Mbps, all at the centre tick."""
    return sim.SimBus([sim.SimServo("XL430-W250", i, baudrate=1_000_000) for i in range(1, 7)])


@pytest.fixture(autouse=True)
def short_sdk_timeouts(monkeypatch):
    """A missing reply costs ~4 ms instead of ~34 ms (the SDK reads this global per call)."""
    import dynamixel_sdk.port_handler as port_handler

    monkeypatch.setattr(port_handler, "LATENCY_TIMER", 1)
