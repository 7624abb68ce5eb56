from robopose.sim import SimServo
from robopose.sim.publish import writer


def test_runs_cover_only_published_items():
    servo = SimServo("AX-12A")
    starts = [start for start, *_ in writer(servo.table)]
    assert starts == [36, 46]  # Present Position..Temperature, then Moving: Registered (44) between


def test_publishing_leaves_registered_alone():
    servo = SimServo("AX-12A")
    assert servo.reg_write(25, b"\x01").value == 0
    servo.advance(0.1)
    assert servo.read(36, 2)[1] == (512).to_bytes(2, "little")
    assert servo.get("Registered") == 1


def test_x_series_published_block_is_one_run():
    (run,) = writer(SimServo("XL430-W250").table)
    assert run[0] == 120 and "Present Position" in run[2]
