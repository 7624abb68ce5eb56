import pytest

import robopose.sim as sim
from robopose.sim import registry


def test_registered_block_adds_and_removes_the_name():
    bus = sim.SimBus()
    with registry.registered("reg-test", bus) as url:
        assert url == "sim://reg-test"
        assert registry.lookup("reg-test") is bus and "reg-test" in registry.names()
    assert "reg-test" not in registry.names()


def test_names_with_url_characters_are_refused():
    with pytest.raises(ValueError, match="no '/'"):
        registry.register("a/b", sim.SimBus())


def test_replace_swaps_the_bus():
    first, second = sim.SimBus(), sim.SimBus()
    registry.register("reg-swap", first)
    try:
        registry.register("reg-swap", second, replace=True)
        assert registry.lookup("reg-swap") is second
    finally:
        registry.unregister("reg-swap")
