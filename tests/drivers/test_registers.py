"""Register tables and error decoding."""

from robopose.drivers.registers import (
    AX_SERIES,
    X_SERIES,
    Register,
    hardware_error_names,
    interpret_status,
    register_table,
)
from robopose.model import servo_model


def test_families_by_protocol():
    assert register_table(servo_model("XL430-W250")) is X_SERIES
    assert register_table(servo_model("AX-12A")) is AX_SERIES
    assert (X_SERIES.goal_position.address, X_SERIES.present_position.address) == (116, 132)
    assert (AX_SERIES.goal_position.address, AX_SERIES.present_position.address) == (30, 36)
    assert AX_SERIES.bus_watchdog is None and X_SERIES.bus_watchdog.address == 98


def test_signed_registers_decode_twos_complement():
    reg = Register("Present Position", 132, 4, signed=True)
    assert reg.decode(0xFFFFFFFF) == -1
    assert reg.decode(2048) == 2048
    assert reg.encode(-1) == b"\xff\xff\xff\xff"
    assert Register("Model Number", 0, 2).decode(0xFFFF) == 0xFFFF


def test_hardware_error_names():
    assert hardware_error_names(2, 0x24) == ("overheating", "overload")
    assert hardware_error_names(2, 0) == ()
    assert hardware_error_names(1, 0x21) == ("input voltage", "overload")
    assert hardware_error_names(1, 0x02) == ()  # angle limit is a command error, not hardware


def test_status_error_byte():
    assert interpret_status(2, 0x80) .alert and interpret_status(2, 0x80).command is None
    assert interpret_status(2, 0x06).command == "Data Limit Error"
    assert not interpret_status(2, 0x06).alert
    ax = interpret_status(1, 0x22)
    assert ax.alert and ax.command == "angle limit" and ax.raw == 0x22
