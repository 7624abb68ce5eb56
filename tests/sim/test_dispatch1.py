"""Protocol 1.0 on the AX-12A, through dynamixel-sdk's Protocol 1.0 packet handler."""

import dynamixel_sdk as dxl
import pytest

import robopose.sim as sim
from robopose.sim import codec1

TORQUE, GOAL, SPEED, PRESENT, MOVING, LOCK, CW_LIMIT, CCW_LIMIT = 24, 30, 32, 36, 46, 47, 6, 8


@pytest.fixture
def ax_bus() -> sim.SimBus:
    return sim.SimBus([sim.SimServo("AX-12A", i, baudrate=1_000_000) for i in (1, 2, 3)])


def test_ping_and_model_number(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    assert ph.ping(port, 2) == (12, dxl.COMM_SUCCESS, 0)
    assert ph.read2ByteTxRx(port, 2, 0) == (12, dxl.COMM_SUCCESS, 0)


def test_protocol_2_client_gets_no_answer(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=2.0)
    assert ph.ping(port, 1)[1] == dxl.COMM_RX_TIMEOUT


def test_goal_position_moves_the_servo_at_moving_speed(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    assert ph.write2ByteTxRx(port, 1, SPEED, 300) == (dxl.COMM_SUCCESS, 0)  # 33.3 rpm
    assert ph.write1ByteTxRx(port, 1, TORQUE, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.write2ByteTxRx(port, 1, GOAL, 812) == (dxl.COMM_SUCCESS, 0)
    ax_bus.step(0.2)
    partway = ph.read2ByteTxRx(port, 1, PRESENT)[0]
    assert 512 < partway < 812
    assert ph.read1ByteTxRx(port, 1, MOVING)[0] == 1
    ax_bus.step(2.0)
    assert ph.read2ByteTxRx(port, 1, PRESENT)[0] == 812
    assert ph.read1ByteTxRx(port, 1, MOVING)[0] == 0


def test_goal_outside_angle_limits_sets_the_angle_limit_bit(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    ph.write2ByteTxRx(port, 1, CCW_LIMIT, 700)
    assert ph.write2ByteTxRx(port, 1, GOAL, 800) == (dxl.COMM_SUCCESS, codec1.ANGLE_LIMIT)
    assert ph.write1ByteTxRx(port, 1, 16, 7) == (dxl.COMM_SUCCESS, codec1.RANGE)


def test_lock_freezes_the_eeprom(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    assert ph.write1ByteTxRx(port, 1, LOCK, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.write2ByteTxRx(port, 1, CW_LIMIT, 100)[1] == codec1.RANGE
    assert ax_bus[1].get("CW Angle Limit") == 0


def test_sync_write_reaches_every_listed_servo(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    group = dxl.GroupSyncWrite(port, ph, GOAL, 2)
    for i in (1, 2, 3):
        assert group.addParam(i, [(500 + i) & 0xFF, (500 + i) >> 8])
    assert group.txPacket() == dxl.COMM_SUCCESS
    assert [ax_bus[i].get("Goal Position") for i in (1, 2, 3)] == [501, 502, 503]


def test_sync_read_is_not_available_in_protocol_1(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    group = dxl.GroupSyncRead(port, ph, PRESENT, 2)
    assert group.txRxPacket() == dxl.COMM_NOT_AVAILABLE


def test_registered_write_and_action(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    assert ph.regWriteTxRx(port, 3, 25, 1, [1]) == (dxl.COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 3, 44)[0] == 1
    ph.action(port, dxl.BROADCAST_ID)
    assert ax_bus[3].get("LED") == 1


def test_overload_bit_in_every_status_and_torque_off_until_power_cycle(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    ph.write1ByteTxRx(port, 2, TORQUE, 1)
    ax_bus.raise_hardware_error(2, "overload")
    assert ph.read1ByteTxRx(port, 2, TORQUE) == (0, dxl.COMM_SUCCESS, codec1.OVERLOAD)
    assert ph.ping(port, 2)[2] == codec1.OVERLOAD
    ax_bus.power_cycle()
    assert ph.ping(port, 2) == (12, dxl.COMM_SUCCESS, 0)


def test_reset_restores_factory_values(connect, ax_bus):
    port, ph = connect(ax_bus, protocol=1.0)
    ph.write1ByteTxRx(port, 3, 5, 0)
    assert ph.factoryReset(port, 3) == (dxl.COMM_SUCCESS, 0)
    assert ax_bus.ids.count(1) == 2  # back to ID 1, still at 1 Mbps (the AX default)
    assert ph.read1ByteTxRx(port, 1, 5)[1] == dxl.COMM_SUCCESS


def test_checksum_error_is_answered_by_the_addressed_servo(ax_bus):
    packet = bytearray(codec1.encode_instruction(1, 0x01))
    packet[-1] ^= 0x55
    record = ax_bus.transact(bytes(packet), 1_000_000)
    (reply,) = codec1.Parser().feed(record.reply_bytes)
    assert reply.id == 1 and reply.first & codec1.CHECKSUM


def test_unknown_instruction_sets_the_instruction_bit(ax_bus):
    record = ax_bus.transact(codec1.encode_instruction(1, 0x08), 1_000_000)
    (reply,) = codec1.Parser().feed(record.reply_bytes)
    assert reply.first == codec1.INSTRUCTION
