import pytest

from robopose.sim.status import ALERT, HardwareError, Result


def test_hardware_error_names_parse_in_cli_spelling():
    assert HardwareError.parse("overload") is HardwareError.OVERLOAD
    assert HardwareError.parse("Input-Voltage") is HardwareError.INPUT_VOLTAGE
    with pytest.raises(ValueError, match="overheating"):
        HardwareError.parse("none")


def test_error_numbers_match_the_protocol():
    assert [r.value for r in Result] == [0, 1, 2, 3, 4, 5, 6, 7]
    assert ALERT == 0x80
