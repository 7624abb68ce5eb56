"""Protocol 2.0 instructions, driven through dynamixel-sdk's PacketHandler and group classes."""

import dynamixel_sdk as dxl
import pytest

import robopose.sim as sim
from robopose.sim.status import ALERT, Result

TORQUE, LED, GOAL, PRESENT, BAUD, MAX_LIMIT, REG = 64, 65, 116, 132, 8, 48, 69


def test_ping_returns_model_number(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.ping(port, 3) == (1060, dxl.COMM_SUCCESS, 0)


def test_missing_id_times_out(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.ping(port, 42)[1] == dxl.COMM_RX_TIMEOUT


def test_wrong_baud_rate_means_silence(connect, six_xl430):
    port, ph = connect(six_xl430, baudrate=57600)
    assert ph.ping(port, 1)[1] == dxl.COMM_RX_TIMEOUT


def test_protocol_1_client_gets_no_answer_from_protocol_2_servos(connect, six_xl430):
    port, ph = connect(six_xl430, protocol=1.0)
    assert ph.ping(port, 1)[1] == dxl.COMM_RX_TIMEOUT


def test_broadcast_ping_finds_every_servo(connect):
    bus = sim.SimBus([sim.SimServo("XM430-W350", 11, baudrate=1_000_000),
                      sim.SimServo("XL330-M288", 12, baudrate=1_000_000)])
    port, ph = connect(bus)
    found, result = ph.broadcastPing(port)
    assert result == dxl.COMM_SUCCESS
    assert found == {11: [1020, 46], 12: [1200, 54]}


def test_write_then_read_back(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.write1ByteTxRx(port, 2, LED, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 2, LED) == (1, dxl.COMM_SUCCESS, 0)
    assert six_xl430[2].get("LED") == 1


def test_eeprom_is_locked_while_torque_is_on(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write1ByteTxRx(port, 1, TORQUE, 1)
    assert ph.write4ByteTxRx(port, 1, MAX_LIMIT, 3000) == (dxl.COMM_SUCCESS, Result.ACCESS)
    ph.write1ByteTxRx(port, 1, TORQUE, 0)
    assert ph.write4ByteTxRx(port, 1, MAX_LIMIT, 3000) == (dxl.COMM_SUCCESS, 0)
    assert six_xl430[1].get("Max Position Limit") == 3000


def test_read_only_and_unused_addresses_refuse_writes(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.write4ByteTxRx(port, 1, PRESENT, 100)[1] == Result.ACCESS
    assert ph.write1ByteTxRx(port, 1, 14, 1)[1] == Result.ACCESS  # no item at 14


def test_value_out_of_range_and_partial_item(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.write1ByteTxRx(port, 1, 68, 5)[1] == Result.DATA_RANGE  # Status Return Level
    assert ph.write1ByteTxRx(port, 1, 11, 2)[1] == Result.DATA_RANGE  # no mode 2
    assert ph.write2ByteTxRx(port, 1, GOAL, 100)[1] == Result.DATA_LENGTH


def test_goal_outside_position_limits_is_data_limit_error(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write4ByteTxRx(port, 1, MAX_LIMIT, 3000)
    assert ph.write4ByteTxRx(port, 1, GOAL, 3500)[1] == Result.DATA_LIMIT
    assert ph.write4ByteTxRx(port, 1, GOAL, 2900)[1] == 0
    ph.write1ByteTxRx(port, 1, 11, 4)  # extended position ignores the limits
    assert ph.write4ByteTxRx(port, 1, GOAL, 10_000)[1] == 0


def test_status_return_level_0_answers_only_ping(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.write1ByteTxRx(port, 1, 68, 0) == (dxl.COMM_SUCCESS, 0)
    assert ph.write1ByteTxRx(port, 1, LED, 1)[0] == dxl.COMM_RX_TIMEOUT
    assert six_xl430[1].get("LED") == 1
    assert ph.read1ByteTxRx(port, 1, LED)[1] == dxl.COMM_RX_TIMEOUT
    assert ph.ping(port, 1)[1] == dxl.COMM_SUCCESS


def test_registered_write_waits_for_action(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.regWriteTxRx(port, 4, LED, 1, [1]) == (dxl.COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 4, REG)[0] == 1
    assert six_xl430[4].get("LED") == 0
    assert ph.action(port, dxl.BROADCAST_ID) == dxl.COMM_SUCCESS
    assert six_xl430[4].get("LED") == 1
    assert ph.read1ByteTxRx(port, 4, REG)[0] == 0


def test_hardware_error_sets_alert_drops_torque_until_reboot(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write1ByteTxRx(port, 5, TORQUE, 1)
    six_xl430.raise_hardware_error(5, "overload")
    value, result, error = ph.read1ByteTxRx(port, 5, TORQUE)
    assert (value, result, error) == (0, dxl.COMM_SUCCESS, ALERT)
    assert ph.read1ByteTxRx(port, 5, 70)[0] == sim.HardwareError.OVERLOAD
    assert ph.write1ByteTxRx(port, 5, TORQUE, 1) == (dxl.COMM_SUCCESS, ALERT)
    assert ph.read1ByteTxRx(port, 5, TORQUE)[0] == 0
    assert ph.reboot(port, 5) == (dxl.COMM_SUCCESS, ALERT)
    assert ph.read1ByteTxRx(port, 5, 70) == (0, dxl.COMM_SUCCESS, 0)
    assert ph.write1ByteTxRx(port, 5, TORQUE, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 5, TORQUE)[0] == 1


def test_unmasked_hardware_error_keeps_torque(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write1ByteTxRx(port, 1, TORQUE, 1)
    six_xl430.raise_hardware_error(1, sim.HardwareError.INPUT_VOLTAGE)  # not in mask 52
    assert ph.read1ByteTxRx(port, 1, TORQUE) == (1, dxl.COMM_SUCCESS, ALERT)


def test_factory_reset_keeps_id_and_baud_with_option_2(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write1ByteTxRx(port, 3, 9, 0)
    assert ph.factoryReset(port, 3, 0x02) == (dxl.COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 3, 9)[0] == 250
    assert ph.factoryReset(port, 3, 0xFF) == (dxl.COMM_SUCCESS, 0)
    # back to ID 1 at 57 600 bit/s: silent on this port
    assert ph.ping(port, 3)[1] == dxl.COMM_RX_TIMEOUT
    assert [s.id for s in six_xl430.servos].count(1) == 2


def test_baud_rate_change_takes_effect_after_the_reply(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.write1ByteTxRx(port, 2, BAUD, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.ping(port, 2)[1] == dxl.COMM_RX_TIMEOUT
    assert six_xl430[2].baudrate == 57600


def test_clear_multi_turn(connect, six_xl430):
    port, ph = connect(six_xl430)
    ph.write1ByteTxRx(port, 1, 11, 4)
    ph.write1ByteTxRx(port, 1, TORQUE, 1)
    ph.write4ByteTxRx(port, 1, GOAL, 2048 + 3 * 4096 + 100)
    six_xl430.step(5.0)
    assert ph.read4ByteTxRx(port, 1, PRESENT)[0] == 2048 + 3 * 4096 + 100
    assert ph.clearMultiTurn(port, 1) == (dxl.COMM_SUCCESS, 0)
    assert ph.read4ByteTxRx(port, 1, PRESENT)[0] == 2148


def test_unknown_instruction_is_instruction_error(connect, six_xl430):
    port, ph = connect(six_xl430)
    assert ph.txRxPacket(port, [0, 0, 0, 0, 1, 3, 0, 0x42, 0, 0])[1:] == (dxl.COMM_SUCCESS,
                                                                        Result.INSTRUCTION)


def _bytes4(value: int) -> list[int]:
    return list(value.to_bytes(4, "little", signed=True))


def test_sync_write_and_sync_read(connect, six_xl430):
    port, ph = connect(six_xl430)
    write = dxl.GroupSyncWrite(port, ph, GOAL, 4)
    read = dxl.GroupSyncRead(port, ph, PRESENT, 4)
    torque = dxl.GroupSyncWrite(port, ph, TORQUE, 1)
    for i in range(1, 7):
        assert write.addParam(i, _bytes4(1000 + 100 * i))
        assert torque.addParam(i, [1])
        assert read.addParam(i)
    assert torque.txPacket() == dxl.COMM_SUCCESS
    assert write.txPacket() == dxl.COMM_SUCCESS
    six_xl430.step(3.0)
    assert read.txRxPacket() == dxl.COMM_SUCCESS
    assert [read.getData(i, PRESENT, 4) for i in range(1, 7)] == [1000 + 100 * i for i in range(1, 7)]
    assert read.fastSyncRead() == dxl.COMM_SUCCESS
    assert [read.getData(i, PRESENT, 4) for i in range(1, 7)] == [1000 + 100 * i for i in range(1, 7)]


def test_fast_sync_read_reply_layout(connect, six_xl430):
    port, ph = connect(six_xl430)
    records = []
    six_xl430.listeners.append(records.append)
    read = dxl.GroupSyncRead(port, ph, PRESENT, 4)
    for i in range(1, 7):
        read.addParam(i)
    assert read.fastSyncRead() == dxl.COMM_SUCCESS
    reply = records[-1].reply_bytes
    assert len(reply) == 8 + 6 * (4 + 4) == 56
    assert reply[4] == 0xFE and reply[9] == 1


def test_sync_read_with_a_missing_servo_fails_like_the_sdk_says(connect, six_xl430):
    port, ph = connect(six_xl430)
    read = dxl.GroupSyncRead(port, ph, PRESENT, 4)
    for i in (1, 2, 9):
        read.addParam(i)
    assert read.txRxPacket() == dxl.COMM_RX_TIMEOUT
    assert read.fastSyncRead() in (dxl.COMM_RX_TIMEOUT, dxl.COMM_RX_CORRUPT)


def test_bulk_write_and_bulk_read(connect, six_xl430):
    port, ph = connect(six_xl430)
    write = dxl.GroupBulkWrite(port, ph)
    assert write.addParam(1, GOAL, 4, _bytes4(3000))
    assert write.addParam(2, LED, 1, [1])
    assert write.txPacket() == dxl.COMM_SUCCESS
    read = dxl.GroupBulkRead(port, ph)
    assert read.addParam(1, GOAL, 4)
    assert read.addParam(2, LED, 1)
    assert read.txRxPacket() == dxl.COMM_SUCCESS
    assert read.getData(1, GOAL, 4) == 3000
    assert read.getData(2, LED, 1) == 1
    assert read.fastBulkRead() == dxl.COMM_SUCCESS
    assert read.getData(1, GOAL, 4) == 3000
    assert read.getData(2, LED, 1) == 1


@pytest.mark.parametrize("model", ["XL430-W250", "XM430-W350", "XL330-M288"])
def test_every_x_model_moves_to_its_goal(connect, model):
    bus = sim.SimBus([sim.SimServo(model, 7, baudrate=1_000_000)])
    port, ph = connect(bus)
    ph.write1ByteTxRx(port, 7, TORQUE, 1)
    ph.write4ByteTxRx(port, 7, GOAL, 1024)
    bus.step(2.0)
    assert ph.read4ByteTxRx(port, 7, PRESENT)[:2] == (1024, dxl.COMM_SUCCESS)
    assert ph.read1ByteTxRx(port, 7, 122)[0] == 0  # Moving
