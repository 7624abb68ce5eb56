"""SimBus: wire timing, the virtual clock, faults, building from an arm."""

import math

import dynamixel_sdk as dxl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robopose.sim as sim
from robopose.config import load_arm
from robopose.errors import UnknownNameError
from robopose.sim import codec2

GOAL, PRESENT = 116, 132


def sync_write(ids, value=2048):
    body = bytearray((0x74, 0x00, 4, 0))
    for i in ids:
        body += bytes((i,)) + value.to_bytes(4, "little")
    return codec2.encode_instruction(0xFE, 0x83, bytes(body))


def sync_read(ids):
    return codec2.encode_instruction(0xFE, 0x82, bytes((0x84, 0x00, 4, 0)) + bytes(ids))


@pytest.mark.parametrize(("rdt", "expected_ms"), [(250, 4.54), (0, 1.54)])
def test_sync_write_plus_sync_read_of_six_costs_the_wire_arithmetic(six_xl430, rdt, expected_ms):
    for servo in six_xl430.servos:
        servo.set("Return Delay Time", rdt)
    ids = range(1, 7)
    write = six_xl430.transact(sync_write(ids), 1_000_000)
    read = six_xl430.transact(sync_read(ids), 1_000_000)
    assert len(write.request) == 44 and len(read.request) == 20
    assert len(read.replies) == 6 and all(len(r.data) == 15 for r in read.replies)
    assert math.isclose((write.duration + read.duration) * 1e3, expected_ms, rel_tol=1e-9)
    assert math.isclose(six_xl430.time, write.duration + read.duration)


def test_replies_are_stamped_in_wire_order(six_xl430):
    read = six_xl430.transact(sync_read([3, 1]), 1_000_000)
    assert [codec2.Parser().feed(r.data)[0].id for r in read.replies] == [3, 1]
    first, second = (r.at for r in read.replies)
    assert math.isclose(first, 16 * 10e-6 + 500e-6 + 15 * 10e-6)
    assert math.isclose(second - first, 500e-6 + 15 * 10e-6)


def test_wire_time_can_be_left_off_the_clock(six_xl430):
    bus = sim.SimBus(six_xl430.servos[:1], charge_wire_time=False)
    bus.transact(codec2.encode_instruction(1, 0x01), 1_000_000)
    assert bus.time == 0.0 and bus.stats.wire_time > 0


def test_motion_happens_only_when_time_is_stepped(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write1ByteTxRx(port, 1, 64, 1)
    ph.write4ByteTxRx(port, 1, GOAL, 3000)
    first = ph.read4ByteTxRx(port, 1, PRESENT)[0]
    assert abs(first - 2048) < 10  # only the few milliseconds of wire time passed
    six_xl430.advance_to(0.1)
    later = ph.read4ByteTxRx(port, 1, PRESENT)[0]
    assert first < later < 3000


def test_dropped_replies_follow_the_seeded_fraction(connect):
    servos = [sim.SimServo("XL430-W250", 1, baudrate=1_000_000)]
    bus = sim.SimBus(servos, faults=sim.Faults(drop=0.3, seed=7))
    port, ph = connect(bus)
    results = [ph.ping(port, 1)[1] for _ in range(60)]
    lost = results.count(dxl.COMM_RX_TIMEOUT)
    assert 8 <= lost <= 30
    assert set(results) == {dxl.COMM_SUCCESS, dxl.COMM_RX_TIMEOUT}


def test_corrupted_replies_fail_the_crc(connect):
    bus = sim.SimBus([sim.SimServo("XL430-W250", 1, baudrate=1_000_000)],
                     faults=sim.Faults(corrupt=1.0, seed=1))
    port, ph = connect(bus)
    assert ph.read4ByteTxRx(port, 1, PRESENT)[1] in (dxl.COMM_RX_CORRUPT, dxl.COMM_RX_TIMEOUT)
    bus.faults.corrupt = 0.0
    assert ph.read4ByteTxRx(port, 1, PRESENT)[1] == dxl.COMM_SUCCESS


def test_muted_servo_goes_quiet_from_its_time_but_still_obeys(connect, six_xl430):
    port, ph = connect(six_xl430)
    six_xl430.mute(2, at=0.5)
    assert ph.ping(port, 2)[1] == dxl.COMM_SUCCESS
    six_xl430.step(0.5)
    assert ph.ping(port, 2)[1] == dxl.COMM_RX_TIMEOUT
    ph.write1ByteTxOnly(port, 2, 65, 1)
    assert six_xl430[2].get("LED") == 1
    six_xl430.unmute(2)
    assert ph.ping(port, 2)[1] == dxl.COMM_SUCCESS


def test_muted_servo_cuts_a_fast_sync_read_short(connect, six_xl430):
    port, ph = connect(six_xl430)
    six_xl430.mute(3)
    group = dxl.GroupSyncRead(port, ph, PRESENT, 4)
    for i in range(1, 7):
        group.addParam(i)
    assert group.fastSyncRead() == dxl.COMM_RX_CORRUPT


def test_scheduled_hardware_error_happens_at_its_time(six_xl430):
    six_xl430[1].set("Torque Enable", 1)
    six_xl430.raise_hardware_error(1, "overheating", at=1.0)
    six_xl430.step(0.9)
    assert six_xl430[1].torque
    six_xl430.step(0.2)
    assert not six_xl430[1].torque
    assert six_xl430[1].get("Hardware Error Status") == sim.HardwareError.OVERHEATING


def test_unknown_hardware_error_and_servo_are_named():
    bus = sim.SimBus([sim.SimServo("XL430-W250", 1)])
    with pytest.raises(ValueError, match="overload"):
        bus.raise_hardware_error(1, "smoke")
    with pytest.raises(UnknownNameError, match="known: 1"):
        bus[9]


def test_from_arm_places_servos_at_the_joint_values():
    arm = load_arm("configs/openmanipulator_x.yaml")
    bus = sim.SimBus.from_arm(arm, joint_values={"joint1": math.pi / 2}, goals={12: 100},
                              return_delay=0)
    assert bus.ids == (11, 12, 13, 14, 15)
    assert all(s.model.name == "XM430-W350" and s.baudrate == 1_000_000 for s in bus.servos)
    spec = arm.servo("joint1")
    expected = 2048 + spec.direction * 1024 + spec.offset / (2 * math.pi / 4096)
    assert bus[11].present_position == round(expected)
    assert bus[12].get("Goal Position") == 100 and bus[12].present_position == 2048
    assert bus[13].get("Return Delay Time") == 0


def test_from_config_builds_a_protocol_1_bus():
    bus = sim.SimBus.from_config("configs/phantomx_pincher.yaml", positions={1: 300})
    assert bus.ids == (1, 2, 3, 4, 5) and bus[1].protocol == 1
    assert bus[1].present_position == 300 and bus[2].present_position == 512


def test_every_transaction_reaches_the_listeners(six_xl430):
    seen = []
    six_xl430.listeners.append(seen.append)
    six_xl430.transact(codec2.encode_instruction(4, 0x01), 1_000_000)
    assert seen[0].request[4] == 4 and len(seen[0].replies) == 1


@settings(max_examples=40)
@given(st.binary(max_size=200))
def test_random_bytes_on_the_bus_never_crash_and_a_ping_still_works(garbage):
    bus = sim.SimBus([sim.SimServo("XL430-W250", 1, baudrate=1_000_000),
                      sim.SimServo("AX-12A", 2, baudrate=1_000_000)])
    bus.transact(garbage, 1_000_000)
    bus.drop_partial()
    record = bus.transact(codec2.encode_instruction(1, 0x01), 1_000_000)
    assert codec2.Parser().feed(record.reply_bytes)[-1].params[1:3] == bytes((0x24, 0x04))
