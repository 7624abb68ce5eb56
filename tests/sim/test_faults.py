import pytest

from robopose.sim import Faults


def test_same_seed_same_faults():
    a, b = Faults(drop=0.5, corrupt=0.5, seed=11), Faults(drop=0.5, corrupt=0.5, seed=11)
    reply = bytes(range(15))
    assert [a.mangle(reply) for _ in range(50)] == [b.mangle(reply) for _ in range(50)]


def test_corrupt_changes_exactly_one_byte_after_the_header():
    faults = Faults(corrupt=1.0, seed=2)
    reply = bytes(range(15))
    for _ in range(20):
        out = faults.mangle(reply)
        diff = [i for i in range(15) if out[i] != reply[i]]
        assert len(diff) == 1 and diff[0] >= 4


def test_no_faults_pass_replies_through():
    assert Faults().mangle(b"abcdef") == b"abcdef"


def test_mute_starts_at_its_time():
    faults = Faults(muted={3: 2.0})
    assert not faults.is_muted(3, 1.9) and faults.is_muted(3, 2.0) and not faults.is_muted(4, 9)


def test_fractions_are_checked():
    with pytest.raises(ValueError, match="drop"):
        Faults(drop=1.5)
