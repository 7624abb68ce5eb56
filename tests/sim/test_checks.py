from robopose.sim import SimServo
from robopose.sim.checks import check_write
from robopose.sim.status import Result


def test_length_is_checked_before_access():
    servo = SimServo("XL430-W250")
    servo.set("Torque Enable", 1)
    assert check_write(servo, 48, b"\x00")[0] is Result.DATA_LENGTH  # a quarter of an EEPROM item
    assert check_write(servo, 48, b"\x00" * 4)[0] is Result.ACCESS


def test_empty_and_out_of_table_writes():
    servo = SimServo("XL330-M288")
    assert check_write(servo, 65, b"")[0] is Result.DATA_LENGTH
    assert check_write(servo, servo.table.size, b"\x00")[0] is Result.ACCESS


def test_values_are_returned_for_the_items_written():
    servo = SimServo("XM430-W350")
    result, values = check_write(servo, 64, b"\x01\x01")
    assert result is Result.OK
    assert [(item.name, value) for item, value in values] == [("Torque Enable", 1), ("LED", 1)]


def test_ax_goal_outside_the_angle_limits():
    servo = SimServo("AX-12A")
    servo.set("CCW Angle Limit", 600)
    assert check_write(servo, 30, (700).to_bytes(2, "little"))[0] is Result.DATA_LIMIT
    assert check_write(servo, 30, (2000).to_bytes(2, "little"))[0] is Result.DATA_RANGE
