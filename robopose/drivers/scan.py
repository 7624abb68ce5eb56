"""Bus discovery: which servos answer on a port, at which baud rate and protocol, and their state."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

from robopose.drivers.bus import DynamixelBus, Ping
from robopose.drivers.calibration_check import read_registers
from robopose.drivers.registers import hardware_error_names, register_table
from robopose.errors import BusError, PortLost
from robopose.model.servo_models import MODELS_BY_NUMBER
from robopose.model.servo_registers import ServoRegisters

MAX_ID = 252


@dataclass(frozen=True)
class FoundServo:
    """One servo found by :func:`scan`. Position and limits are raw [ticks]; ``hardware_error``
    lists decoded error names (empty when healthy); ``velocity_limit`` is the Velocity Limit
    register [its units of ``velocity_unit`` rev/min] and ``registers`` the servo's own
    calibration registers; fields the model does not have (or that could not be read) are
    ``None``."""

    id: int
    model_number: int
    model_name: str
    firmware: int
    baudrate: int
    protocol: int
    position: int | None
    min_limit: int | None
    max_limit: int | None
    hardware_error: tuple[str, ...]
    velocity_limit: int | None = None
    registers: ServoRegisters | None = None

    def format(self) -> str:
        limits = "-" if self.min_limit is None else f"{self.min_limit}..{self.max_limit}"
        position = "-" if self.position is None else str(self.position)
        errors = ", ".join(self.hardware_error) or "none"
        return (f"id {self.id:>3}  {self.model_name:<12} fw {self.firmware:<3} {self.baudrate:>8} bit/s  "
                f"protocol {self.protocol}  position {position:>6}  limits {limits:<11}  "
                f"hardware error: {errors}")


def _details(bus: DynamixelBus, ping: Ping) -> FoundServo:
    model = MODELS_BY_NUMBER.get(ping.model_number)
    name = model.name if model else f"model {ping.model_number}"
    position = low = high = velocity = None
    registers = None
    errors: tuple[str, ...] = ()
    if model is not None:
        table = register_table(model)
        try:
            position, status = bus.read_status(ping.id, table.present_position)
            low = bus.read(ping.id, table.min_position)
            high = bus.read(ping.id, table.max_position)
            if table.hardware_error is not None:
                errors = hardware_error_names(2, bus.read(ping.id, table.hardware_error))
            else:  # Protocol 1.0: the hardware bits ride in every status packet
                errors = hardware_error_names(1, status.raw)
            if table.velocity_limit is not None:
                velocity = bus.read(ping.id, table.velocity_limit)
            registers = read_registers(bus, ping.id, table)
        except PortLost:
            raise
        except BusError:  # the servo answered the ping: list it with what could be read
            pass
    return FoundServo(ping.id, ping.model_number, name, ping.firmware, bus.baudrate, bus.protocol,
                      position, low, high, errors, velocity, registers)


def _pings(bus: DynamixelBus, ids: Iterable[int]) -> Iterator[Ping]:
    for servo_id in ids:
        try:
            answer = bus.ping(servo_id)
        except PortLost:
            raise
        except BusError:  # replies of the wrong shape, or refusals: nothing to list
            continue
        if answer is not None:
            yield answer


def scan_iter(port: str, baudrates: Sequence[int] = (1_000_000,), protocols: Iterable[int] = (2,),
              ids: Iterable[int] | None = None,
              latency_timer_ms: float | None = None) -> Iterator[FoundServo]:
    """:func:`scan`, one servo at a time as it is found (so a caller can show what was found
    before a :class:`~robopose.errors.PortLost` ends the scan)."""
    for protocol in protocols:
        for baud in baudrates:
            bus = DynamixelBus(port, baud, protocol, retries=0, latency_timer_ms=latency_timer_ms)
            with bus:
                if protocol == 2 and ids is None:
                    pings: Iterable[Ping] = bus.broadcast_ping()
                else:
                    pings = _pings(bus, ids or range(MAX_ID + 1))
                for ping in pings:
                    yield _details(bus, ping)


def scan(port: str, baudrates: Sequence[int] = (1_000_000,), protocols: Iterable[int] = (2,),
         ids: Iterable[int] | None = None, latency_timer_ms: float | None = None) -> list[FoundServo]:
    """Every servo answering on ``port`` at each of ``baudrates`` and ``protocols``.

    Protocol 2.0 uses one broadcast ping per baud rate (unless ``ids`` is given); Protocol 1.0
    pings ``ids`` (default 0..252) one by one. A servo whose replies keep the wrong shape is
    left out; a lost port raises :class:`~robopose.errors.PortLost`."""
    return list(scan_iter(port, baudrates, protocols, ids, latency_timer_ms))
