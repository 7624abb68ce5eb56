"""Indirect addressing as ROBOTIS's indirect_address example uses it (X430 layout)."""

import dynamixel_sdk as dxl

import robopose.sim as sim
from robopose.sim.status import Result

INDIRECT_ADDRESS_1, INDIRECT_DATA_1 = 168, 224
GOAL, LED, PRESENT, MOVING = 116, 65, 132, 122


def map_items(ph, port, servo_id):
    targets = [GOAL, GOAL + 1, GOAL + 2, GOAL + 3, LED, PRESENT, PRESENT + 1, PRESENT + 2,
               PRESENT + 3, MOVING]
    for k, target in enumerate(targets):
        assert ph.write2ByteTxRx(port, servo_id, INDIRECT_ADDRESS_1 + 2 * k, target) == (
            dxl.COMM_SUCCESS, 0)


def test_sync_write_and_read_through_indirect_data(connect):
    bus = sim.SimBus([sim.SimServo("XM430-W350", i, baudrate=1_000_000) for i in (1, 2)])
    port, ph = connect(bus)
    write = dxl.GroupSyncWrite(port, ph, INDIRECT_DATA_1, 5)
    read = dxl.GroupSyncRead(port, ph, INDIRECT_DATA_1 + 5, 5)
    goals = {1: 500, 2: 3500}
    for i in (1, 2):
        map_items(ph, port, i)
        ph.write1ByteTxRx(port, i, 64, 1)
        assert write.addParam(i, [*goals[i].to_bytes(4, "little"), 1])
        assert read.addParam(i)
    assert write.txPacket() == dxl.COMM_SUCCESS
    assert [bus[i].get("Goal Position") for i in (1, 2)] == [500, 3500]
    assert bus[1].get("LED") == 1
    bus.step(0.05)
    assert read.txRxPacket() == dxl.COMM_SUCCESS
    assert read.getData(2, INDIRECT_DATA_1 + 9, 1) == 1  # still moving
    bus.step(3.0)
    assert read.txRxPacket() == dxl.COMM_SUCCESS
    assert [read.getData(i, INDIRECT_DATA_1 + 5, 4) for i in (1, 2)] == [500, 3500]
    assert read.getData(2, INDIRECT_DATA_1 + 9, 1) == 0


def test_indirect_writes_pass_the_target_checks():
    servo = sim.SimServo("XL430-W250")
    # EEPROM (below 64) cannot be a target at all
    assert servo.write(INDIRECT_ADDRESS_1, (48).to_bytes(2, "little")) is Result.DATA_RANGE
    for k in range(4):
        assert servo.write(INDIRECT_ADDRESS_1 + 2 * k, (GOAL + k).to_bytes(2, "little")) is Result.OK
    assert servo.write(INDIRECT_DATA_1, b"\x00") is Result.DATA_LENGTH  # a quarter of an item
    servo.set("Max Position Limit", 3000)
    assert servo.write(INDIRECT_DATA_1, (3500).to_bytes(4, "little")) is Result.DATA_LIMIT
    assert servo.write(INDIRECT_DATA_1, (2500).to_bytes(4, "little")) is Result.OK
    assert servo.get("Goal Position") == 2500
    assert servo.read(INDIRECT_DATA_1, 4) == (Result.OK, (2500).to_bytes(4, "little"))


def test_pointer_into_indirect_data_and_mixed_writes_are_refused():
    servo = sim.SimServo("XL330-M288")
    servo.write(INDIRECT_ADDRESS_1, INDIRECT_DATA_1.to_bytes(2, "little"))
    assert servo.write(INDIRECT_DATA_1, b"\x01") is Result.ACCESS
    assert servo.write(INDIRECT_ADDRESS_1 + 2, (9999).to_bytes(2, "little")) is Result.DATA_RANGE
