"""Group transactions against the simulated bus: Sync Write, (Fast) Sync Read, re-reads of the
servos that did not answer, Protocol 1.0 servo by servo."""

import pytest

from robopose.drivers import DynamixelBus
from robopose.drivers.bus_groups import little_endian
from robopose.drivers.registers import AX_SERIES, X_SERIES

IDS = [11, 12, 13, 14, 15]


@pytest.mark.parametrize("fast", [False, True])
def test_group_read_and_sync_write(bus, fast):
    dyn, sim_bus = bus
    dyn.sync_write(X_SERIES.goal_position, [(i, 2000 + i) for i in IDS])
    assert [sim_bus[i].get("Goal Position") for i in IDS] == [2000 + i for i in IDS]
    result = dyn.read_group(X_SERIES.present_position, IDS, fast=fast)
    assert result.values == {i: sim_bus[i].get("Present Position") for i in IDS}
    assert not result.missing and set(result.errors) == set(IDS)


def test_group_read_retries_past_drops_and_counts(bus):
    dyn, sim_bus = bus
    sim_bus.faults.drop = 0.2
    reads = [dyn.read_group(X_SERIES.present_position, IDS, retries=4) for _ in range(30)]
    assert dyn.retry_count > 0
    assert sum(len(r.missing) for r in reads) <= 2


def test_a_silent_servo_does_not_hide_the_ones_after_it(bus):
    dyn, sim_bus = bus
    sim_bus.mute(12)
    result = dyn.read_group(X_SERIES.present_position, IDS, retries=1)
    assert result.missing == [12]
    assert set(result.values) == {11, 13, 14, 15}


def test_protocol_1_reads_the_group_servo_by_servo(pincher, simbus):
    sim_bus, url = simbus(pincher)
    ids = [s.id for s in pincher.servos]
    with DynamixelBus(url, pincher.bus.baudrate, 1, latency_timer_ms=0.5) as dyn:
        dyn.sync_write(AX_SERIES.goal_position, [(i, 500 + i) for i in ids])
        sim_bus.mute(3)
        result = dyn.read_group(AX_SERIES.present_position, ids, fast=True, retries=1)
    assert [sim_bus[i].get("Goal Position") for i in ids] == [500 + i for i in ids]
    assert result.missing == [3] and dyn.retry_count == 1
    assert result.values == {i: sim_bus[i].get("Present Position") for i in ids if i != 3}


def test_an_empty_group_is_empty_and_register_bytes_are_little_endian(bus):
    dyn, _ = bus
    dyn.sync_write(X_SERIES.goal_position, [])
    assert dyn.read_group(X_SERIES.present_position, []).values == {}
    assert little_endian([0x34, 0x12]) == 0x1234
