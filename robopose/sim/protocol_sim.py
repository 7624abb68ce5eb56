"""pyserial handler for ``sim://`` URLs: a serial port whose other end is a :class:`SimBus`.

pyserial imports this module as ``<package>.protocol_sim`` for every package listed in
``serial.protocol_handler_packages``; ``import robopose.sim`` (or a driver that only appends
the string ``"robopose.sim"``) makes ``serial.serial_for_url("sim://NAME")`` land here.

URL grammar::

    sim://NAME[?config=PATH][&seed=N][&drop=F][&corrupt=F][&return_delay=N]

``NAME`` is looked up in :mod:`robopose.sim.registry`. If it is not registered and ``config``
names an arm file, a bus is built from it (servos, IDs, models, baud rate and protocol from its
``servos`` and ``bus`` sections) and registered as ``NAME``, so a test can fetch the same object
with ``registry.lookup(NAME)``. ``seed``, ``drop`` and ``corrupt`` set that new bus's faults,
``return_delay`` every servo's Return Delay Time [2 µs units]. Replies are computed inside
``write()``, no threads: ``read()`` returns at once with what is there, whatever the timeout.
"""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

from serial.serialutil import PortNotOpenError, SerialBase, SerialException

from robopose.errors import RoboposeError
from robopose.sim import registry
from robopose.sim.bus import SimBus
from robopose.sim.faults import Faults

OPTIONS = ("config", "seed", "drop", "corrupt", "return_delay")


def bus_for_url(url: str) -> SimBus:
    """The bus ``url`` names, built from ``config`` and registered if it is new."""
    parts = urlsplit(url)
    if parts.scheme != "sim" or not parts.netloc:
        raise SerialException(f"expected sim://NAME[?config=PATH&...], got {url!r}")
    name = parts.netloc
    try:
        query = {k: v[-1] for k, v in parse_qs(parts.query, keep_blank_values=True).items()}
    except ValueError as exc:
        raise SerialException(f"{url}: {exc}") from None
    unknown = sorted(set(query) - set(OPTIONS))
    if unknown:
        raise SerialException(f"{url}: unknown option {unknown[0]!r}; known: {', '.join(OPTIONS)}")
    if name in registry.names():
        return registry.lookup(name)
    if "config" not in query:
        known = ", ".join(registry.names()) or "(none)"
        raise SerialException(f"{url}: no simulated bus {name!r} is registered (registered: "
                              f"{known}); add ?config=PATH to build one from an arm file")
    try:
        faults = Faults(drop=float(query.get("drop", 0)), corrupt=float(query.get("corrupt", 0)),
                        seed=int(query.get("seed", 0)))
        delay = int(query["return_delay"]) if "return_delay" in query else None
        bus = SimBus.from_config(query["config"], faults=faults, return_delay=delay, name=name)
    except (RoboposeError, ValueError, OSError) as exc:
        raise SerialException(f"{url}: {exc}") from exc
    registry.register(name, bus, replace=True)
    return bus


class Serial(SerialBase):
    """A serial port wired to a simulated bus; the bus answers synchronously in ``write()``."""

    is_open: bool  # pyserial's own flag (SerialBase is untyped)

    def __init__(self, *args, **kwargs) -> None:
        self.bus: SimBus | None = None
        self._rx = bytearray()
        super().__init__(*args, **kwargs)

    def open(self) -> None:
        if self.is_open:
            raise SerialException("Port is already open.")
        if self._port is None:
            raise SerialException("Port must be configured before it can be used.")
        self.bus = bus_for_url(self._port)
        self._rx = bytearray()
        self.is_open = True

    def close(self) -> None:
        self.is_open = False
        self._rx = bytearray()

    def _reconfigure_port(self, *args, **kwargs) -> None:
        """Settings are kept by SerialBase; the bus reads the baud rate at each write."""

    def from_url(self, url: str) -> None:
        bus_for_url(url)

    @property
    def in_waiting(self) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        return len(self._rx)

    def read(self, size: int = 1) -> bytes:
        if not self.is_open:
            raise PortNotOpenError()
        data = bytes(self._rx[:size])
        del self._rx[:size]
        return data

    def write(self, data) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        data = bytes(data)
        assert self.bus is not None
        record = self.bus.transact(data, self._baudrate)
        for reply in record.replies:
            self._rx += reply.data
        return len(data)

    def reset_input_buffer(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()
        self._rx.clear()

    def reset_output_buffer(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()

    @property
    def out_waiting(self) -> int:
        return 0

    def flush(self) -> None:
        pass

    def _update_break_state(self) -> None:
        pass

    def _update_rts_state(self) -> None:
        pass

    def _update_dtr_state(self) -> None:
        pass

    @property
    def cts(self) -> bool:
        return True

    @property
    def dsr(self) -> bool:
        return True

    @property
    def ri(self) -> bool:
        return False

    @property
    def cd(self) -> bool:
        return True
