"""The simulated bus: servos sharing one line, a clock, wire timing and injected faults.

:meth:`SimBus.transact` takes the bytes a host wrote and returns what comes back, each reply
stamped with the moment it would be complete on a real wire: 10 bits per byte at the baud rate,
and each answering servo's Return Delay Time after the line goes quiet.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from robopose.errors import UnknownNameError
from robopose.model.arm import Arm
from robopose.model.ticks import joint_to_ticks_exact
from robopose.sim import codec1, codec2, dispatch1, dispatch2
from robopose.sim.clock import Clock, VirtualClock
from robopose.sim.faults import Faults
from robopose.sim.guard import Guard
from robopose.sim.servo import SimServo
from robopose.sim.status import HardwareError

BITS_PER_BYTE = 10  # start bit, 8 data bits, stop bit
INTER_BYTE_TIMEOUT = 0.01  # [s] of silence after which the servos drop a half-received packet


class Reply(NamedTuple):
    """Reply bytes that are complete on the wire ``at`` [s] after the request started."""

    at: float
    data: bytes


class Transaction(NamedTuple):
    """One host write and what the bus did with it. ``duration`` [s] is the wire time: the
    request, every Return Delay Time and every reply."""

    time: float
    baudrate: int
    request: bytes
    replies: tuple[Reply, ...]
    duration: float

    @property
    def reply_bytes(self) -> bytes:
        return b"".join(r.data for r in self.replies)


def wire_time(n_bytes: int, baudrate: float) -> float:
    """Seconds that ``n_bytes`` take on a line at ``baudrate`` [bit/s]."""
    return n_bytes * BITS_PER_BYTE / baudrate


@dataclass
class BusStats:
    transactions: int = 0
    wire_time: float = 0.0  # [s] summed over all transactions
    replies: int = 0


class SimBus:
    """Servos on one simulated line.

    ``clock`` defaults to a :class:`VirtualClock`: motion advances only through :meth:`step` /
    :meth:`advance_to` and, when ``charge_wire_time`` is true, by each transaction's wire time.
    """

    def __init__(self, servos: Iterable[SimServo] = (), *, clock: Clock | None = None,
                 faults: Faults | None = None, charge_wire_time: bool = True,
                 name: str = "bus") -> None:
        self.name = name
        self.clock: Clock = clock if clock is not None else VirtualClock()
        self.faults = faults if faults is not None else Faults()
        self.charge_wire_time = charge_wire_time
        self.stats = BusStats()
        self.listeners: list[Callable[[Transaction], None]] = []
        self._servos: list[SimServo] = []
        # (time [s], servo, error): the servo itself, since the host may change its ID meanwhile
        self._scheduled: list[tuple[float, SimServo, HardwareError]] = []
        self._groups_cache: tuple[tuple, list] | None = None
        # the pty server's thread transacts while the owner may step time or inject faults
        self.lock = threading.RLock()
        self._parsers: dict[int, codec1.Parser | codec2.Parser] = {1: codec1.Parser(), 2: codec2.Parser()}
        self.guard = Guard(f"simulated bus {name!r}")
        self._quiet_since = -math.inf  # bus time [s] when the last request's bytes ended
        for servo in servos:
            self.add(servo)

    # ------------------------------------------------------------------ building
    @classmethod
    def from_arm(cls, arm: Arm, *, joint_values: Mapping[str, float] | None = None,
                 positions: Mapping[int, int] | None = None, goals: Mapping[int, int] | None = None,
                 return_delay: int | None = None, **kwargs) -> SimBus:
        """One servo per :class:`~robopose.model.ServoSpec`, at the arm's baud rate and protocol.

        Each servo starts where ``joint_values`` [rad or m] put its joint (default: every joint at
        0), converted with the spec's direction, ratio and offset; ``positions`` overrides that
        with raw Present Positions [ticks] by servo ID; each servo holds the calibration registers
        its spec records (Homing Offset, reverse, operating mode). ``goals`` leaves a stale Goal Position
        [ticks] in RAM by ID (default: Goal = Present). ``return_delay`` sets every servo's
        Return Delay Time [2 µs units]. Other keywords go to the constructor.
        """
        values = joint_values or {}
        servos = []
        for spec in arm.servos:
            tick = round(joint_to_ticks_exact(float(values.get(spec.joint, 0.0)), spec,
                                              spec.servo_model))
            tick = (positions or {}).get(spec.id, tick)
            servo = SimServo(spec.model, spec.id, baudrate=arm.bus.baudrate, position=tick,
                             goal=(goals or {}).get(spec.id))
            registers = spec.registers  # the servo-side calibration the config was taken against
            if not registers.is_default:
                servo.set("Homing Offset", registers.homing_offset)
                servo.set("Drive Mode", int(registers.reverse))
                servo.set("Operating Mode", registers.operating_mode or 3)
                servo.turn_by_hand(tick)
                servo.set("Goal Position", (goals or {}).get(spec.id, tick))
            if return_delay is not None:
                servo.set("Return Delay Time", return_delay)
            servos.append(servo)
        kwargs.setdefault("name", arm.name)
        return cls(servos, **kwargs)

    @classmethod
    def from_config(cls, path: str | Path, **kwargs) -> SimBus:
        """:meth:`from_arm` on the arm that ``robopose.config.load_arm`` reads from ``path``."""
        from robopose.config import load_arm

        return cls.from_arm(load_arm(path), **kwargs)

    def add(self, servo: SimServo) -> SimServo:
        servo.time = max(servo.time, self.clock.now())
        servo.last_contact = servo.time
        self._servos.append(servo)
        self._groups_cache = None
        return servo

    def remove(self, servo_id: int) -> SimServo:
        servo = self[servo_id]
        self._servos.remove(servo)
        self._groups_cache = None
        return servo

    @property
    def servos(self) -> tuple[SimServo, ...]:
        return tuple(self._servos)

    @property
    def ids(self) -> tuple[int, ...]:
        return tuple(s.id for s in self._servos)

    def __getitem__(self, servo_id: int) -> SimServo:
        for servo in self._servos:
            if servo.id == servo_id:
                return servo
        raise UnknownNameError("servo id", str(servo_id), [str(i) for i in self.ids])

    # ------------------------------------------------------------------ time
    @property
    def time(self) -> float:
        return self.clock.now()

    def step(self, dt: float) -> None:
        """Let ``dt`` [s] of virtual time pass and move the servos accordingly."""
        self.advance_to(self.clock.now() + dt)

    def advance_to(self, t: float) -> None:
        """Move virtual time on to ``t`` [s] (a real clock only lets the servos catch up)."""
        with self.lock:
            if self.clock.virtual and t > self.clock.now():
                self.clock.advance(t - self.clock.now())
            self._sync()

    def _sync(self) -> None:
        now = self.clock.now()
        while self._scheduled and self._scheduled[0][0] <= now:
            at, servo, flag = self._scheduled.pop(0)
            self._advance_servos(at)
            if servo in self._servos:
                servo.trip(flag)
        self._advance_servos(now)

    def _advance_servos(self, t: float) -> None:
        for servo in self._servos:
            if servo.time < t:
                servo.advance(t)

    # ------------------------------------------------------------------ faults
    def mute(self, servo_id: int, at: float | None = None) -> None:
        """Servo ``servo_id`` stops answering from bus time ``at`` [s] (default: now)."""
        self.faults.muted[servo_id] = self.clock.now() if at is None else at

    def unmute(self, servo_id: int) -> None:
        self.faults.muted.pop(servo_id, None)

    def raise_hardware_error(self, servo_id: int, error: HardwareError | str,
                             at: float | None = None) -> None:
        """Servo ``servo_id`` detects ``error`` now or at bus time ``at`` [s]: Alert in every
        status, torque off if Shutdown masks it (by default overload and overheating), until a
        reboot."""
        flag = HardwareError.parse(error) if isinstance(error, str) else error
        servo = self[servo_id]  # fail now on an unknown ID, not when the time comes
        with self.lock:
            self._scheduled.append((self.clock.now() if at is None else at, servo, flag))
            self._scheduled.sort(key=lambda event: event[0])
            self._sync()

    def power_cycle(self) -> None:
        """Every servo restarts (what clears a Protocol 1.0 servo's shutdown)."""
        with self.lock:
            self._sync()
            for servo in self._servos:
                servo.reboot()

    # ------------------------------------------------------------------ the wire
    def transact(self, data: bytes, baudrate: float) -> Transaction:
        """Hand the servos ``data`` written by a host at ``baudrate`` [bit/s]; collect replies.

        Never raises on any ``data``: a bug met while answering is logged once per kind by
        :attr:`guard`, the half-parsed bytes are dropped and the replies so far go out.
        """
        with self.lock:
            return self._transact(bytes(data), baudrate)

    @property
    def internal_errors(self) -> dict[str, int]:
        """Unexpected exceptions met while answering, by kind (see :mod:`robopose.sim.guard`)."""
        return dict(self.guard.seen)

    def _transact(self, data: bytes, baudrate: float) -> Transaction:
        now = self.clock.now()
        if not 0 < baudrate < math.inf:  # a line at 0 bit/s (or NaN) carries nothing
            record = Transaction(now, 0, data, (), 0.0)
            self.stats.transactions += 1
            for listener in self.listeners:
                listener(record)
            return record
        try:
            self._sync()
        except Exception as exc:
            self.guard.record(exc, data)
        now = self.clock.now()
        if now - self._quiet_since > INTER_BYTE_TIMEOUT:
            self.drop_partial()  # the rest of a packet cut short never came in time
        cursor = wire_time(len(data), baudrate)
        self._quiet_since = now + cursor
        replies: list[Reply] = []
        try:
            for protocol, listeners in self._groups(baudrate):
                handler = dispatch2.handle if protocol == 2 else dispatch1.handle
                for packet in self._parsers[protocol].feed(data):
                    if not listeners:
                        continue
                    cut = False
                    for answer in handler(listeners, packet, now):  # type: ignore[arg-type]
                        if answer.follows and cut:
                            continue
                        cut = self.faults.is_muted(answer.servo.id, now)
                        reply = None if cut else self.faults.mangle(answer.data)
                        if reply is None:
                            cut = True
                            continue
                        delay = 0.0 if answer.follows else answer.servo.return_delay
                        cursor += delay + wire_time(len(reply), baudrate)
                        replies.append(Reply(cursor, reply))
        except Exception as exc:
            self.guard.record(exc, data)
            self.drop_partial()
        record = Transaction(now, int(baudrate), data, tuple(replies), cursor)
        self.stats.transactions += 1
        self.stats.wire_time += cursor
        self.stats.replies += len(replies)
        if self.charge_wire_time and self.clock.virtual:
            self.clock.advance(cursor)
        for listener in self.listeners:
            listener(record)
        return record

    def _groups(self, baudrate: float) -> list[tuple[int, list[SimServo]]]:
        """(protocol, servos that understand ``baudrate``) for each protocol on the bus. Versions
        only grow, so their sum changes whenever any servo's ID, baud or protocol may have."""
        key = (baudrate, len(self._servos), sum(s.version for s in self._servos))
        if self._groups_cache is not None and self._groups_cache[0] == key:
            return self._groups_cache[1]
        groups: dict[int, list[SimServo]] = {}
        for servo in self._servos:
            group = groups.setdefault(servo.protocol, [])
            if servo.hears(baudrate):
                group.append(servo)
        result = sorted(groups.items())
        self._groups_cache = (key, result)
        return result

    def drop_partial(self) -> None:
        """Forget a half-received packet (the servos' inter-byte timeout)."""
        for parser in self._parsers.values():
            parser.drop_partial()


__all__ = ["BITS_PER_BYTE", "INTER_BYTE_TIMEOUT", "BusStats", "Reply", "SimBus", "Transaction", "wire_time"]
