"""Port names and the connect check in plain words."""

from robopose.errors import ServoMismatch
from robopose.ui.hardware.ports import PortLease, describe_mismatch, system_ports


def test_a_mismatch_reads_as_found_missing_and_mismatched():
    exc = ServoMismatch([(11, "XM430-W350"), (12, "XM430-W350")], [(11, "XL430-W250")],
                        ["id 11 (joint joint1): expected XM430-W350 (model 1020), found "
                         "XL430-W250 (model 1060)", "id 12 (XM430-W350, joint joint2): no reply"])
    lines = describe_mismatch(exc)
    assert lines[0] == "Found 1 of the 2 servos the config lists; nothing was moved."
    assert "Missing: id 12 (XM430-W350, joint joint2)" in lines
    assert any(line.startswith("Mismatched: id 11") and "found XL430-W250" in line
               for line in lines)


def test_system_ports_are_device_names():
    ports = system_ports()
    assert all(isinstance(p, str) and p for p in ports)


def test_a_lease_without_release_is_a_plain_port():
    lease = PortLease("/dev/ttyUSB0")
    assert lease.release is None and lease.latency_ms is None
