"""End to end through a pseudo-terminal with the unmodified dynamixel-sdk PortHandler."""

import os
import time

import dynamixel_sdk as dxl
import pytest

import robopose.sim as sim
from robopose.sim.pty_server import PtyServer

pytestmark = pytest.mark.skipif(not hasattr(os, "openpty"), reason="needs pseudo-terminals")


@pytest.fixture(autouse=True)
def sdk_default_timeouts(monkeypatch):
    """Another thread or process answers here: give it the SDK's full ~34 ms, not ~4 ms."""
    import dynamixel_sdk.port_handler as port_handler

    monkeypatch.setattr(port_handler, "LATENCY_TIMER", 16)


@pytest.fixture
def served(tmp_path):
    bus = sim.SimBus([sim.SimServo("XL430-W250", i, baudrate=1_000_000) for i in (1, 2, 3)])
    server = PtyServer(bus, realtime=False, link=tmp_path / "ttySIM")
    server.start()
    port = dxl.PortHandler(str(tmp_path / "ttySIM"))
    try:
        assert port.openPort()
        ph = dxl.PacketHandler(2.0)
        deadline = time.monotonic() + 5.0  # the responder thread may start late on a busy machine
        while ph.ping(port, 1)[1] != dxl.COMM_SUCCESS and time.monotonic() < deadline:
            pass
        yield bus, port, ph, server
    finally:
        if port.is_open:
            port.closePort()
        server.stop()
    assert server.error is None
    assert not (tmp_path / "ttySIM").exists()


def test_unmodified_port_handler_pings_writes_and_sync_reads(served):
    bus, port, ph, _ = served
    assert ph.ping(port, 2) == (1060, dxl.COMM_SUCCESS, 0)
    assert ph.write1ByteTxRx(port, 2, 64, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.write4ByteTxRx(port, 2, 116, 2500) == (dxl.COMM_SUCCESS, 0)
    bus.step(1.0)
    read = dxl.GroupSyncRead(port, ph, 132, 4)
    for i in (1, 2, 3):
        read.addParam(i)
    assert read.txRxPacket() == dxl.COMM_SUCCESS
    assert [read.getData(i, 132, 4) for i in (1, 2, 3)] == [2048, 2500, 2048]


def test_the_baud_rate_set_on_the_pty_decides_who_answers(served):
    _, port, ph, server = served
    assert port.setBaudRate(57600)
    assert server.baudrate() == 57600
    assert ph.ping(port, 1)[1] == dxl.COMM_RX_TIMEOUT
    assert port.setBaudRate(1_000_000)
    assert ph.ping(port, 1)[1] == dxl.COMM_SUCCESS


def test_garbage_on_the_line_does_not_stop_the_server(served):
    _, port, ph, server = served
    port.writePort(bytes(range(256)) + b"\xff\xff\xfd\x00\x01\xff\xff")
    port.clearPort()
    assert ph.ping(port, 3)[1] in (dxl.COMM_SUCCESS, dxl.COMM_RX_CORRUPT, dxl.COMM_RX_TIMEOUT)
    assert ph.ping(port, 3)[1] == dxl.COMM_SUCCESS
    assert server.error is None
