"""The register logic of one servo, without a bus."""

import pytest

from robopose.errors import UnknownNameError
from robopose.sim import SimServo
from robopose.sim.status import HardwareError, Result


def le(value: int, size: int = 4) -> bytes:
    return value.to_bytes(size, "little", signed=True)


def test_initial_values_come_from_the_emanual_data():
    servo = SimServo("XM430-W350", 11, baudrate=1_000_000)
    assert servo.get("Model Number") == 1020
    assert servo.get("Return Delay Time") == 250
    assert servo.get("Shutdown") == 52
    assert servo.get("Current Limit") == 1193
    assert servo.baudrate == 1_000_000 and servo.id == 11
    assert servo.present_position == 2048 == servo.get("Goal Position")


def test_unknown_item_lists_the_known_ones():
    with pytest.raises(UnknownNameError, match="Goal Position"):
        SimServo("XL430-W250").get("Goal Current")  # XL430 has no current control


def test_stale_goal_does_not_move_until_torque_is_on():
    servo = SimServo("XL430-W250", position=1000, goal=3000)
    servo.advance(1.0)
    assert servo.present_position == 1000
    assert servo.write(64, b"\x01") is Result.OK
    servo.advance(3.0)
    assert servo.present_position == 3000


def test_a_hand_turns_the_horn_past_the_limits_and_it_stays_there():
    servo = SimServo("XL430-W250", position=2048, goal=1000)
    servo.set("Max Position Limit", 3000)
    servo.set("Homing Offset", 100)
    servo.turn_by_hand(3200)
    servo.advance(1.0)
    assert servo.present_position == 3200 == servo.get("Present Position")
    assert servo.get("Goal Position") == 1000  # the stale goal is untouched


def test_write_spanning_several_items_is_atomic():
    servo = SimServo("XL430-W250")
    # Profile Acceleration, Profile Velocity, Goal Position in one write; goal over the limit
    servo.set("Max Position Limit", 3000)
    data = le(10) + le(20) + le(3500)
    assert servo.write(108, data) is Result.DATA_LIMIT
    assert servo.get("Profile Acceleration") == 0
    assert servo.write(108, le(10) + le(20) + le(2500)) is Result.OK
    assert (servo.get("Profile Acceleration"), servo.get("Profile Velocity")) == (10, 20)


def test_read_past_the_table_is_an_access_error():
    servo = SimServo("XL330-M288")
    assert servo.read(servo.table.size - 1, 4)[0] is Result.ACCESS
    assert servo.read(132, 0)[0] is Result.DATA_LENGTH


def test_homing_offset_and_reverse_drive_mode_shift_present_position():
    servo = SimServo("XL430-W250", position=1000)
    servo.write(20, le(500))
    assert servo.present_position == 1500
    servo.write(10, b"\x01")  # reverse: the same shaft angle reads mirrored
    assert servo.present_position == 4096 - (1000) + 500
    servo.write(20, le(0))
    servo.write(10, b"\x00")
    assert servo.present_position == 1000


def test_reverse_drive_mode_reaches_goals_in_its_own_frame():
    servo = SimServo("XL430-W250")
    servo.write(10, b"\x01")
    servo.write(64, b"\x01")
    servo.write(116, le(1500))
    servo.advance(2.0)
    assert servo.present_position == 1500
    assert servo.get("Present Velocity") == 0


def test_profile_velocity_sets_the_speed():
    servo = SimServo("XM430-W350")
    servo.write(112, le(50))  # 50 × 0.229 rpm = 11.45 rpm ≈ 781 ticks/s
    servo.write(64, b"\x01")
    servo.write(116, le(2048 + 1000))
    servo.advance(0.5)
    assert servo.get("Present Velocity") == 50
    assert servo.get("Moving") == 1
    assert abs(servo.present_position - (2048 + 0.5 * 50 * 0.229 / 60 * 4096)) < 5
    servo.advance(2.0)
    assert servo.present_position == 3048 and servo.get("Moving") == 0


def test_time_based_profile_from_drive_mode_bit_2():
    servo = SimServo("XL430-W250")
    servo.write(10, b"\x04")
    servo.write(108, le(200))  # ramp 200 ms
    servo.write(112, le(1000))  # whole move 1000 ms
    servo.write(64, b"\x01")
    servo.write(116, le(3048))
    servo.advance(0.95)
    assert servo.get("Moving") == 1
    servo.advance(1.05)
    assert servo.present_position == 3048 and servo.get("Moving") == 0


def test_load_and_current_are_plausible_while_accelerating():
    servo = SimServo("XM430-W350")
    servo.write(108, le(100))
    servo.write(64, b"\x01")
    idle = servo.get("Present Current")
    servo.write(116, le(4000))
    servo.advance(0.05)
    pushing = servo.get("Present Current")
    assert 0 <= idle < pushing <= servo.get("Current Limit")
    assert 110 <= servo.get("Present Input Voltage") <= 120
    assert 25 <= servo.get("Present Temperature") <= 40


def test_bus_watchdog_stops_the_servo_and_blocks_goals():
    servo = SimServo("XL430-W250")
    servo.write(64, b"\x01")
    servo.write(98, b"\x05")  # 100 ms
    servo.write(116, le(4000))
    servo.last_contact = 0.0
    servo.advance(1.0)
    stopped = servo.present_position
    assert 2048 < stopped < 4000
    assert servo.get("Bus Watchdog") == -1
    assert servo.write(116, le(3000)) is Result.DATA_RANGE
    assert servo.write(98, b"\x00") is Result.OK
    assert servo.write(116, le(3000)) is Result.OK


def test_overheating_trips_when_the_temperature_limit_is_crossed():
    servo = SimServo("XL430-W250")
    servo.temperature = 80.0
    servo.write(64, b"\x01")
    servo.advance(0.01)
    assert servo.hardware_error & HardwareError.OVERHEATING
    assert not servo.torque


def test_supply_out_of_the_voltage_limits_raises_input_voltage_error():
    servo = SimServo("XL330-M288")  # Shutdown 53 includes input voltage
    servo.write(64, b"\x01")
    servo.supply_voltage = 9.0
    servo.advance(0.01)
    assert servo.get("Hardware Error Status") == HardwareError.INPUT_VOLTAGE
    assert not servo.torque
    servo.supply_voltage = 5.0
    servo.reboot()
    assert servo.get("Hardware Error Status") == 0


def test_reboot_restores_ram_and_keeps_eeprom():
    servo = SimServo("XL430-W250")
    servo.write(9, b"\x00")
    servo.write(65, b"\x01")
    servo.reboot()
    assert servo.get("Return Delay Time") == 0 and servo.get("LED") == 0


def test_clear_multi_turn_refuses_while_moving():
    servo = SimServo("XL430-W250")
    servo.write(11, b"\x04")
    servo.write(64, b"\x01")
    servo.write(116, le(20_000))
    servo.advance(0.5)
    assert servo.clear_multi_turn() is Result.RESULT_FAIL


def test_protocol_type_switches_an_x_servo_to_protocol_1():
    servo = SimServo("XL430-W250")
    assert servo.write(13, b"\x01") is Result.OK
    assert servo.protocol == 1
