"""The sim:// pyserial handler and its URL grammar."""

import importlib
import subprocess
import sys

import pytest
import serial

import robopose.sim as sim
from robopose.sim import codec2

PING_1 = codec2.encode_instruction(1, 0x01)


@pytest.fixture
def bus():
    bus = sim.SimBus([sim.SimServo("XL430-W250", 1, baudrate=1_000_000)])
    with sim.registered("proto", bus):
        yield bus


def test_serial_for_url_reaches_the_registered_bus(bus):
    port = serial.serial_for_url("sim://proto", baudrate=1_000_000, timeout=0)
    assert port.in_waiting == 0
    assert port.write(PING_1) == len(PING_1)
    assert port.in_waiting == 14
    reply = port.read(100)
    assert codec2.Parser().feed(reply)[0].params == bytes((0, 0x24, 0x04, 46))
    assert port.read(1) == b""
    port.write(PING_1)
    port.reset_input_buffer()
    assert port.in_waiting == 0
    port.close()
    assert bus.stats.transactions == 2


def test_the_port_baud_rate_decides_who_listens(bus):
    port = serial.serial_for_url("sim://proto", baudrate=57600)
    port.write(PING_1)
    assert port.in_waiting == 0
    port.baudrate = 1_000_000
    port.write(PING_1)
    assert port.in_waiting == 14


def test_config_in_the_url_builds_and_registers_a_bus():
    try:
        port = serial.serial_for_url(
            "sim://omx-url?config=configs/openmanipulator_x.yaml&return_delay=0&seed=3",
            baudrate=1_000_000)
        built = sim.lookup("omx-url")
        assert built.ids == (11, 12, 13, 14, 15)
        assert built[11].get("Return Delay Time") == 0
        port.write(codec2.encode_instruction(11, 0x01))
        assert port.in_waiting == 14
        # a second open of the same name gets the same bus
        again = serial.serial_for_url("sim://omx-url", baudrate=1_000_000)
        assert again.bus is built
    finally:
        sim.unregister("omx-url")


@pytest.mark.parametrize(("url", "message"), [
    ("sim://nobody", "no simulated bus 'nobody'"),
    ("sim://x?colour=red", "unknown option 'colour'"),
    ("sim://x?config=configs/missing.yaml", "missing.yaml"),
])
def test_bad_urls_say_what_is_wrong(url, message):
    with pytest.raises(serial.SerialException, match=message):
        serial.serial_for_url(url)


def test_registry_refuses_a_second_bus_under_one_name(bus):
    with pytest.raises(ValueError, match="already registered"):
        sim.register("proto", sim.SimBus())
    assert sim.lookup("proto") is bus
    with pytest.raises(KeyError, match="proto"):
        sim.lookup("other")


def test_handler_package_is_listed_once():
    importlib.reload(sim)
    assert serial.protocol_handler_packages.count("robopose.sim") == 1


def test_handler_loads_lazily_from_the_package_name_alone():
    code = (
        "import serial\n"
        "serial.protocol_handler_packages.append('robopose.sim')\n"
        "try:\n"
        "    serial.serial_for_url('sim://none')\n"
        "except serial.SerialException as exc:\n"
        "    print('handler:', exc)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "handler: sim://none: no simulated bus" in out.stdout, out.stderr
