"""Fixtures for driver tests: bundled arms, simulated buses under unique sim:// names, and a
driver clock that runs on the simulated bus's virtual time."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
_names = itertools.count()



@pytest.fixture(scope="session")
def omx():
    from robopose.config import load_arm

    return load_arm(CONFIGS / "openmanipulator_x.yaml")


@pytest.fixture(scope="session")
def koch():
    from robopose.config import load_arm

    return load_arm(CONFIGS / "koch_v1_1.yaml")


@pytest.fixture(scope="session")
def pincher():
    from robopose.config import load_arm

    return load_arm(CONFIGS / "phantomx_pincher.yaml")


@pytest.fixture
def simbus():
    """``simbus(arm, **from_arm options) -> (SimBus, url)``; unregistered after the test."""
    import robopose.sim as sim

    made: list[str] = []

    def make(arm, **options):
        bus = sim.SimBus.from_arm(arm, **options)
        name = f"drivers-test-{next(_names)}"
        made.append(name)
        return bus, sim.register(name, bus)

    yield make
    for name in made:
        sim.unregister(name)


@pytest.fixture
def connect(simbus):
    """``connect(arm, **from_arm options) -> (ArmLink, SimBus, BusTime)`` over ``sim://``."""
    import robopose.sim as sim
    from robopose.drivers import ArmLink, DynamixelBus

    links = []

    def make(arm, retries: int = 2, **options):
        bus, url = simbus(arm, **options)
        link = ArmLink(arm, DynamixelBus(url, arm.bus.baudrate, arm.bus.protocol, retries=retries,
                                         latency_timer_ms=0.5)).connect()
        links.append(link)
        return link, bus, sim.BusTime(bus)

    yield make
    for link in links:
        link.close()


@pytest.fixture
def bus(omx, simbus):
    """``(DynamixelBus, SimBus)``: the OpenMANIPULATOR-X's simulated bus, connected."""
    from robopose.drivers import DynamixelBus

    sim_bus, url = simbus(omx)
    dyn = DynamixelBus(url, latency_timer_ms=0.5, retries=2).connect()
    yield dyn, sim_bus
    dyn.close()


def _goal_writes(sim_bus, address: int, size: int) -> list[tuple[int, int]]:
    """Record every ``(id, ticks)`` the host asks a servo to take as Goal Position (register at
    ``address``, ``size`` bytes): Write, Reg Write and Sync Write on either protocol, accepted
    or not. Returns the list the recording appends to."""
    seen: list[tuple[int, int]] = []

    def value(data: bytes) -> int:
        raw = int.from_bytes(data, "little")
        return raw - (1 << 8 * size) if size == 4 and raw >> 31 else raw

    def record(tr) -> None:
        req = tr.request
        if req[:3] == b"\xff\xff\xfd":
            servo_id, inst, params, wide = req[4], req[7], req[8:-2], 2
        else:
            servo_id, inst, params, wide = req[2], req[4], req[5:-1], 1
        start = int.from_bytes(params[:wide], "little")
        if inst in (0x03, 0x04):  # write, reg write
            data = params[wide:]
            if start <= address and address + size <= start + len(data):
                seen.append((servo_id, value(data[address - start:address - start + size])))
        elif inst == 0x83:  # sync write: address, length, then (id, data) per servo
            length = int.from_bytes(params[wide:2 * wide], "little")
            body = params[2 * wide:]
            if start <= address and address + size <= start + length:
                for k in range(0, len(body) - length + 1, length + 1):
                    chunk = body[k + 1:k + 1 + length]
                    seen.append((body[k], value(chunk[address - start:address - start + size])))

    sim_bus.listeners.append(record)
    return seen


@pytest.fixture
def goal_writes():
    """``goal_writes(sim_bus, address, size)``: see :func:`_goal_writes`."""
    return _goal_writes
