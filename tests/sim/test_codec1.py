import dynamixel_sdk as dxl
from hypothesis import given
from hypothesis import strategies as st

from robopose.sim import codec1

PING_1 = bytes.fromhex("FF FF 01 02 01 FB")


class CapturePort:
    def __init__(self):
        self.sent = b""
        self.is_using = False

    def clearPort(self):
        pass

    def writePort(self, packet):
        self.sent = bytes(packet)
        return len(packet)


def test_ping_matches_the_sdk():
    port = CapturePort()
    tx = [0, 0, 1, 2, 0x01, 0]
    assert dxl.PacketHandler(1.0).txPacket(port, tx) == dxl.COMM_SUCCESS
    assert port.sent == PING_1 == codec1.encode_instruction(1, 0x01)


@given(st.integers(0, 253), st.integers(0, 255), st.binary(max_size=40))
def test_round_trip(servo_id, first, params):
    (packet,) = codec1.Parser().feed(codec1.encode_status(servo_id, first, params))
    assert (packet.id, packet.first, packet.params) == (servo_id, first, params)


@given(st.binary(max_size=300))
def test_random_bytes_never_crash_and_a_following_packet_is_found(garbage):
    parser = codec1.Parser()
    parser.feed(garbage)
    parser.drop_partial()
    found = parser.feed(PING_1)
    assert any(isinstance(p, codec1.Packet) and p.raw == PING_1 for p in found)


def test_extra_ff_before_the_header_is_skipped():
    (packet,) = codec1.Parser().feed(b"\xff" + PING_1)
    assert packet.raw == PING_1


def test_bad_checksum_is_reported():
    (bad,) = codec1.Parser().feed(PING_1[:-1] + b"\x00")
    assert isinstance(bad, codec1.BadPacket) and bad.id == 1
