"""Names under which simulated buses are reachable as ``sim://NAME``."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

from robopose.errors import UnknownNameError
from robopose.sim.bus import SimBus

_buses: dict[str, SimBus] = {}
_lock = threading.Lock()


def register(name: str, bus: SimBus, *, replace: bool = False) -> str:
    """Make ``bus`` reachable as ``sim://name``; returns that URL."""
    if not name or "/" in name or "?" in name:
        raise ValueError(f"bus name {name!r} must be non-empty and contain no '/' or '?'")
    with _lock:
        if not replace and name in _buses and _buses[name] is not bus:
            raise ValueError(f"sim://{name} is already registered; unregister it or pass replace=True")
        _buses[name] = bus
    return f"sim://{name}"


def lookup(name: str) -> SimBus:
    with _lock:
        try:
            return _buses[name]
        except KeyError:
            raise UnknownNameError("simulated bus", name, sorted(_buses)) from None


def unregister(name: str) -> None:
    with _lock:
        _buses.pop(name, None)


def names() -> tuple[str, ...]:
    with _lock:
        return tuple(sorted(_buses))


@contextmanager
def registered(name: str, bus: SimBus) -> Iterator[str]:
    """``with registered("arm", bus) as url:`` — ``url`` is ``sim://arm`` for the block."""
    url = register(name, bus)
    try:
        yield url
    finally:
        unregister(name)
