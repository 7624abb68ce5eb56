import pytest

from robopose.sim import RealClock, VirtualClock


def test_virtual_clock_moves_only_when_told():
    clock = VirtualClock()
    assert clock.now() == 0.0
    clock.advance(0.25)
    clock.set(1.0)
    assert clock.now() == 1.0 and clock.virtual
    with pytest.raises(ValueError, match="back"):
        clock.advance(-1)
    with pytest.raises(ValueError, match="back"):
        clock.set(0.5)


def test_real_clock_is_monotonic_and_ignores_advance():
    import time

    before = time.monotonic()
    clock = RealClock()
    first = clock.now()
    clock.advance(100.0)
    later = clock.now()
    # never more than the wall clock moved meanwhile, however slowly this runs: the 100 s is ignored
    assert 0.0 <= first <= later <= time.monotonic() - before and not clock.virtual


def test_bus_time_sleeping_moves_the_bus_on():
    from robopose.sim import BusTime, SimBus, SimServo

    bus = SimBus([SimServo("XL430-W250", 1)], clock=VirtualClock())
    time = BusTime(bus)
    assert time.now() == 0.0
    time.sleep_until(0.5)
    assert time.now() == bus.time == 0.5
