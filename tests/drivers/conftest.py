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
