import robopose.sim as sim
from robopose.sim import codec1, codec2
from robopose.sim.describe import describe


def test_protocol_2_transaction_line():
    bus = sim.SimBus([sim.SimServo("XL430-W250", 1, baudrate=1_000_000)])
    record = bus.transact(codec2.encode_instruction(1, 0x01), 1_000_000)
    text = describe(record, hex_dump=True)
    assert text.startswith("t=0.000000s P2 PING id 1 (10 B) -> 1 replies (14 B), wire 0.740 ms")
    assert "> ff ff fd 00 01 03 00 01 19 4e" in text


def test_protocol_1_and_garbage():
    bus = sim.SimBus([sim.SimServo("AX-12A", 1, baudrate=1_000_000)])
    assert "P1 PING id 1" in describe(bus.transact(codec1.encode_instruction(1, 0x01), 1e6))
    assert "unparsed" in describe(bus.transact(b"\x00\x01", 1e6))
