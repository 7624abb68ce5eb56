"""DynamixelBus against the simulated bus: single-servo transactions, typed errors, retries,
the lock (group transactions: test_bus_groups)."""

import threading

import pytest

from robopose.drivers import DynamixelBus
from robopose.drivers.registers import X_SERIES
from robopose.errors import BusError, ServoFault, ServoTimeout

IDS = [11, 12, 13, 14, 15]


def test_constructor_does_no_io():
    bus = DynamixelBus("/dev/does-not-exist")
    assert not bus.connected
    with pytest.raises(BusError, match="cannot open port '/dev/does-not-exist'"):
        bus.connect()
    with pytest.raises(BusError, match="not connected"):
        bus.ping(1)


def test_bad_settings_are_refused_with_the_valid_ones():
    with pytest.raises(BusError, match=r"4500000 bit/s cannot be set.*1000000"):
        DynamixelBus("sim://x", 4_500_000)
    with pytest.raises(BusError, match="protocol must be 1 or 2"):
        DynamixelBus("sim://x", protocol=3)


def test_ping_read_write(bus):
    dyn, sim_bus = bus
    ping = dyn.ping(11)
    assert ping.model_number == 1020 and ping.firmware > 0
    assert dyn.ping(99) is None
    assert dyn.retry_count == 2  # the silent ID was retried
    dyn.write(12, X_SERIES.goal_position, 2100)
    assert sim_bus[12].get("Goal Position") == 2100
    assert dyn.read(12, X_SERIES.present_position) == sim_bus[12].get("Present Position")


def test_rejected_write_names_servo_register_and_reason(bus):
    dyn, _sim_bus = bus
    dyn.write(11, X_SERIES.torque_enable, 1)
    with pytest.raises(ServoFault, match=r"servo 11: .*writing Operating Mode = 4: Access Error"):
        dyn.write(11, X_SERIES.operating_mode, 4)  # EEPROM is locked while torque is on


def test_silent_servo_raises_a_timeout_naming_it(bus):
    dyn, sim_bus = bus
    sim_bus.mute(13)
    with pytest.raises(ServoTimeout, match="servo 13: reading Present Position"):
        dyn.read(13, X_SERIES.present_position)


def test_threads_sharing_the_bus_never_collide(bus):
    dyn, _ = bus
    failures = []

    def worker():
        for _ in range(40):
            try:
                dyn.read_group(X_SERIES.present_position, IDS, retries=0)
            except BusError as exc:  # "Port is in use" would land here
                failures.append(exc)

    threads = [threading.Thread(target=worker) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not failures


def test_broadcast_ping_finds_every_servo(bus):
    dyn, _ = bus
    assert [p.id for p in dyn.broadcast_ping()] == IDS


def test_close_is_idempotent(bus):
    dyn, _ = bus
    dyn.close()
    dyn.close()
    assert not dyn.connected


class LateFirstReply:
    """A servo 11 on a pty that starts listening only ``delay`` [s] after the first request
    (late for the host's timeout), then answers the queued requests one by one, 1 ms apart, as
    a busy servo or simulator would (ping: model 1020; reads: firmware 46)."""

    def __init__(self, delay: float) -> None:
        import os
        import tty

        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        self.path = os.ttyname(self.slave)
        self.delay = delay
        self.stopping = False
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    @staticmethod
    def _status(params: list[int]) -> bytes:
        from dynamixel_sdk import PacketHandler

        body = [0xFF, 0xFF, 0xFD, 0x00, 11, (len(params) + 4) & 0xFF, 0, 0x55, 0x00, *params]
        crc = PacketHandler(2.0).updateCRC(0, body, len(body))
        return bytes([*body, crc & 0xFF, crc >> 8])

    def _serve(self) -> None:
        import os
        import select
        import time

        first = True
        buffer = b""
        while not self.stopping:
            ready, _, _ = select.select([self.master], [], [], 0.01)
            if not ready:
                continue
            if first:
                first = False
                time.sleep(self.delay)  # the host times out and sends its retry meanwhile
            buffer += os.read(self.master, 256)
            while len(buffer) >= 10 and buffer[:3] == b"\xff\xff\xfd":
                size = 7 + buffer[5] + (buffer[6] << 8)
                if len(buffer) < size:
                    break
                packet, buffer = buffer[:size], buffer[size:]
                reply = self._status([0xFC, 0x03, 46] if packet[7] == 0x01 else [46])
                os.write(self.master, reply)
                time.sleep(0.001)

    def close(self) -> None:
        import os

        self.stopping = True
        self.thread.join()
        os.close(self.master)
        os.close(self.slave)


def test_a_late_reply_never_passes_for_the_next_one():
    # The host gives up after 2·1 + 2 ms and then waits as long again before its retry: a reply
    # 6 ms late lands mid-wait. (At 8 ms it would race the retry itself, which no wait can tell
    # from the retry's own reply.)
    # On a busy machine the host itself may be descheduled past the reply's arrival and take it
    # in time, with no retry: that run proves nothing about late replies, so try again (each
    # run's ping must be right either way).
    retried = 0
    for _ in range(5):
        server = LateFirstReply(delay=0.006)
        try:
            dyn = DynamixelBus(server.path, latency_timer_ms=1, retries=2).connect()
            ping = dyn.ping(11)
            dyn.close()
        finally:
            server.close()
        assert (ping.model_number, ping.firmware) == (1020, 46)
        retried += dyn.retry_count >= 1
        if retried:
            break
    assert retried, "the reply never came late enough to need the retry"


def _status2(servo_id: int, params: list[int], error: int = 0) -> bytes:
    from dynamixel_sdk import PacketHandler

    body = [0xFF, 0xFF, 0xFD, 0x00, servo_id, (len(params) + 4) & 0xFF, 0, 0x55, error, *params]
    crc = PacketHandler(2.0).updateCRC(0, body, len(body))
    return bytes([*body, crc & 0xFF, crc >> 8])


def _late_before_next_reply(dyn, stale: bytes, times: int = 1) -> None:
    """Put ``stale`` in front of the sim's next ``times`` replies, as a reply to an earlier
    request that arrives only after the next request went out."""
    ser = dyn.wire.port.ser
    write = ser.write
    left = [times]

    def late_write(data):
        count = write(data)
        if left[0] > 0:
            left[0] -= 1
            ser._rx[:0] = stale
        return count

    ser.write = late_write


@pytest.mark.parametrize("stale_params", [[0xFC, 0x03, 0x2E], [], [0x10, 0x20]],
                         ids=["late ping reply", "bare status", "two bytes"])
def test_a_reply_of_the_wrong_length_is_not_data(bus, stale_params):
    dyn, sim_bus = bus
    sim_bus[12].set("Goal Position", 2100)
    _late_before_next_reply(dyn, _status2(12, stale_params))
    assert dyn.read(12, X_SERIES.torque_enable) == 0  # not 0xFC, nor a CRC byte
    assert dyn.retry_count == 1
    _late_before_next_reply(dyn, _status2(12, stale_params))
    assert dyn.read(12, X_SERIES.goal_position) == 2100


def test_a_bare_refusal_is_a_fault_not_data(bus):
    dyn, _ = bus
    _late_before_next_reply(dyn, _status2(12, [], error=0x07))  # Access Error, no data
    with pytest.raises(ServoFault, match="reading Torque Enable"):
        dyn.read(12, X_SERIES.torque_enable)


def test_wrong_length_replies_in_a_group_read_are_re_read(bus):
    dyn, sim_bus = bus
    # 2 bytes where 4 were asked for: with its CRC, as many bytes as the SDK slices out
    _late_before_next_reply(dyn, _status2(11, [0x01, 0x02]))
    result = dyn.read_group(X_SERIES.present_position, IDS)
    assert result.missing == []
    assert result.values == {i: sim_bus[i].get("Present Position") for i in IDS}
    assert dyn.retry_count >= 1


def test_a_late_ping_reply_is_not_data_on_protocol_1(pincher, simbus):
    sim_bus, url = simbus(pincher)
    dyn = DynamixelBus(url, 1_000_000, 1, latency_timer_ms=0.5).connect()
    try:
        sim_bus[3].set("Goal Position", 600)
        body = [3, 2, 0]  # id 3, LEN 2: a ping's status, no parameters
        stale = bytes([0xFF, 0xFF, *body, ~sum(body) & 0xFF])
        _late_before_next_reply(dyn, stale)
        from robopose.drivers.registers import AX_SERIES

        assert dyn.read(3, AX_SERIES.torque_enable) == 0  # not the stale packet's checksum
        assert dyn.retry_count == 1
        _late_before_next_reply(dyn, stale)
        assert dyn.read(3, AX_SERIES.goal_position) == 600
    finally:
        dyn.close()


def test_a_fast_sync_read_reply_of_the_wrong_length_is_re_read(bus):
    dyn, sim_bus = bus
    # a late reply to a fast read of servos 11 and 12 (the error byte of 11 is the status's)
    blocks = [11, 0x01, 0x02, 0x03, 0x04, 0xAA, 0xBB, 0x00, 12, 0x05, 0x06, 0x07, 0x08]
    _late_before_next_reply(dyn, _status2(0xFE, blocks))
    result = dyn.read_group(X_SERIES.present_position, [11], fast=True)
    assert result.values == {11: sim_bus[11].get("Present Position")}
    assert dyn.retry_count == 1
