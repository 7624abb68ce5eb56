"""The arm link: an arm's servo map on one :class:`~robopose.drivers.servo_bus.ServoBus` —
units, torque, watchdog, goals, and the reads and holds a stream needs.

:meth:`ArmLink.connect` runs the connect check (:mod:`robopose.drivers.link_check`: models,
limits, operating modes, calibration registers; nothing written). Everything above the link
talks to it, never to the bus: it reads Present Position (:meth:`ArmLink.read_present_ticks`,
:meth:`ArmLink.read_positions`), converts (:meth:`ArmLink.to_ticks`, :meth:`ArmLink.to_joint`,
the goal range), sends goals and holds every servo where it stands
(:meth:`ArmLink.hold_at_present`, the one statement of "hold at present").
"""
from __future__ import annotations

import contextlib
from collections.abc import Iterable, Sequence

import numpy as np

from robopose.drivers.link_check import ServoLink, check_servos
from robopose.drivers.registers import WATCHDOG_UNIT_S, Register, RegisterTable, StatusError
from robopose.drivers.servo_bus import ServoBus, SyncResult
from robopose.drivers.units import TickMap
from robopose.errors import BusError, PortLost, ServoSilent, ServoTimeout, UnknownNameError
from robopose.model import Arm, Pose


class ArmLink:
    """``arm``'s servos on ``bus``. The constructor does no I/O; :meth:`connect` does."""

    def __init__(self, arm: Arm, bus: ServoBus) -> None:
        if bus.protocol != arm.bus.protocol:
            raise BusError(f"the bus speaks protocol {bus.protocol}, {arm.name}'s servos "
                           f"protocol {arm.bus.protocol}")
        self.arm = arm
        self.bus = bus
        self.servos: tuple[ServoLink, ...] = ()
        self._ticks: TickMap | None = None
        self.ids: list[int] = []

    # ------------------------------------------------------------------ connect
    def connect(self) -> ArmLink:
        """Open the bus and check every servo (:func:`~robopose.drivers.link_check.check_servos`);
        raises :class:`ServoMismatch` listing all problems at once. Writes nothing."""
        self.bus.connect()
        links = check_servos(self.arm, self.bus)
        self.servos = links
        self.ids = [s.id for s in links]
        self._ticks = TickMap([s.spec for s in links], [s.model for s in links],
                              [s.tick_low for s in links], [s.tick_high for s in links],
                              [s.hard_low for s in links], [s.hard_high for s in links])
        return self

    def close(self) -> None:
        self.bus.close()

    def __enter__(self) -> ArmLink:
        return self.connect()

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------------------ helpers
    @property
    def connected(self) -> bool:
        """Whether :meth:`connect` checked the servos (and the port is still open)."""
        return self._ticks is not None and self.bus.connected

    @property
    def lost(self) -> PortLost | None:
        """The error that lost the port for good, or ``None`` while it stands."""
        return self.bus.lost

    @property
    def ticks(self) -> TickMap:
        """Joint values ↔ ticks for the servos in link order; :class:`BusError` before
        :meth:`connect`."""
        if self._ticks is None:
            raise BusError(f"connect the arm link to {self.bus.port_name!r} first")
        return self._ticks

    @property
    def protocol(self) -> int:
        return self.bus.protocol

    @property
    def retry_count(self) -> int:
        """The bus's retries so far."""
        return self.bus.retry_count

    def to_ticks(self, values: np.ndarray) -> np.ndarray:
        """Goal Position [ticks, link order] for joint values [rad or m]; refuses what is not
        finite or not within the goal range (see :meth:`TickMap.to_ticks`)."""
        return self.ticks.to_ticks(values)

    def to_joint(self, ticks: np.ndarray) -> np.ndarray:
        """Joint values [rad or m, link order] at positions ``ticks``."""
        return self.ticks.to_joint(ticks)

    @property
    def tick_low(self) -> np.ndarray:
        """The lowest goal each servo may get now [ticks, link order]."""
        return self.ticks.tick_low

    @property
    def tick_high(self) -> np.ndarray:
        """The highest goal each servo may get now [ticks, link order]."""
        return self.ticks.tick_high

    @property
    def joint_per_tick(self) -> np.ndarray:
        """One tick in joint units [rad or m], per servo."""
        return self.ticks.joint_per_tick

    @property
    def table(self) -> RegisterTable:
        """The register table shared by this arm's servos (one protocol per bus)."""
        return self.servos[0].table

    @property
    def indices(self) -> np.ndarray:
        """Tree indices of the servoed joints, in link order."""
        return np.array([s.index for s in self.servos], dtype=np.int64)

    def lower(self) -> np.ndarray:
        return np.array([s.lower for s in self.servos])

    def upper(self) -> np.ndarray:
        return np.array([s.upper for s in self.servos])

    def velocity_caps(self) -> np.ndarray:
        return np.array([s.spec.velocity_cap for s in self.servos])

    def link_for(self, joint: str) -> ServoLink:
        for s in self.servos:
            if s.joint == joint:
                return s
        raise UnknownNameError("joint with a servo", joint, [s.joint for s in self.servos])

    def select(self, joints: Iterable[str] | None) -> list[ServoLink]:
        """The links of ``joints`` (all when ``None``)."""
        return list(self.servos) if joints is None else [self.link_for(j) for j in joints]

    # ------------------------------------------------------------------ reading and torque
    def read_present(self, retries: int | None = None) -> np.ndarray:
        """Present positions of every servo [rad or m, link order]; raises
        :class:`ServoTimeout` naming the servo that stays silent."""
        result = self.bus.read_group(self.table.present_position, self.ids, retries=retries)
        if result.missing:
            first = next(s for s in self.servos if s.id == result.missing[0])
            raise ServoTimeout(first.id, f"reading Present Position of joint {first.joint!r}")
        ticks = np.array([result.values[i] for i in self.ids], dtype=float)
        return self.ticks.to_joint(ticks)

    def read_present_ticks(self, retries: int | None = None) -> np.ndarray:
        """Present Position of every servo now [ticks, link order], re-read up to
        ``retries`` times (default: the bus's); raises :class:`ServoSilent` naming a servo that
        stays silent."""
        result = self.bus.read_group(self.table.present_position, self.ids, retries=retries)
        if result.missing:
            servo = next(s for s in self.servos if s.id == result.missing[0])
            attempts = 1 + (self.bus.retries if retries is None else retries)
            raise ServoSilent(servo.id, servo.joint, "Present Position", attempts)
        return np.array([result.values[i] for i in self.ids], dtype=np.int64)

    def read_all(self, reg: Register, *, fast: bool = False,
                 retries: int | None = None) -> SyncResult:
        """One group read of ``reg`` from every servo (``fast``: Fast Sync Read), re-reading the
        silent ones up to ``retries`` times (default: the bus's); those still silent are left
        in ``missing``, the status error bytes of the others in ``errors``."""
        return self.bus.read_group(reg, self.ids, fast=fast, retries=retries)

    def read_positions(self, *, fast: bool = False, retries: int | None = None) -> SyncResult:
        """:meth:`read_all` of Present Position."""
        return self.bus.read_group(self.table.present_position, self.ids, fast=fast,
                                   retries=retries)

    def read_register(self, servo_id: int, reg: Register) -> int:
        """One register of one servo (see :meth:`ServoBus.read`)."""
        return self.bus.read(servo_id, reg)

    def read_register_status(self, servo_id: int, reg: Register) -> tuple[int, StatusError]:
        """One register of one servo with the status error byte of its reply (Protocol 1.0
        carries the hardware-error bits there)."""
        return self.bus.read_status(servo_id, reg)

    def pose_from(self, values: np.ndarray, base: Pose | None = None) -> Pose:
        """A full pose: ``values`` [link order] for the servoed joints, the rest from ``base``
        (default: the tree's zero pose)."""
        base = base if base is not None else self.arm.tree.zero_pose()
        q = base.q.copy()
        q[self.indices] = values
        return base.with_q(q)

    def read_pose(self, base: Pose | None = None) -> Pose:
        """The arm's measured pose (joints without a servo from ``base``)."""
        return self.pose_from(self.read_present(), base)

    def torque_on(self, joints: Sequence[str] | None = None) -> np.ndarray:
        """Enable torque without moving: Goal Position := Present Position first, then Torque
        Enable. Returns the present positions [rad or m, link order] the servos now hold (a
        servo one tick past a limit holds at the limit, one tick away).

        A servo that stands outside the goal range it accepts (moved there by hand) would refuse
        that goal and, torque on, run to whatever goal it held before; so then nothing is written
        and :class:`BusError` names the servos. Standing outside the limits in force but inside
        that range is fine: goals may lead back from there (:meth:`TickMap.lead_in_from`)."""
        chosen = {s.id for s in self.select(joints)}
        table = self.table
        result = self.bus.read_group(table.present_position, self.ids)
        if result.missing:
            first = next(s for s in self.servos if s.id == result.missing[0])
            raise ServoTimeout(first.id, f"reading Present Position of joint {first.joint!r} "
                                         "before torque on")
        outside = [f"id {s.id} (joint {s.joint}) is at {result.values[s.id]} ticks, outside "
                   f"{s.hard_low}..{s.hard_high}" for s in self.servos
                   if s.id in chosen and not s.hard_low <= result.values[s.id] <= s.hard_high]
        if outside:
            raise BusError("torque stays off: " + "; ".join(outside) + ". The servo would refuse "
                           "Goal Position there and run to an earlier goal; move the joint back "
                           "inside its position limits by hand")
        present = np.array([result.values[i] for i in self.ids], dtype=np.int64)
        self.ticks.lead_in_from(present)
        # Goal := Present, kept in the goal range: it differs only for a servo one tick past a
        # limit, which the range's rounding puts at the limit (no jump: one tick).
        holding = self.holding_ticks(present)
        goals = [(i, int(t)) for i, t in zip(self.ids, holding.tolist()) if i in chosen]
        self.sync_write_confirmed(table.goal_position, goals, "torque stays off")
        for servo_id in self.ids:
            if servo_id in chosen:
                self.bus.write(servo_id, table.torque_enable, 1)
        return self.ticks.to_joint(np.array([result.values[i] for i in self.ids], dtype=float))

    def sync_write_confirmed(self, reg: Register, values: list[tuple[int, int]], refusal: str) -> None:
        """Sync Write ``values`` (``(id, value)``) and read them back, sending once more when
        one did not take: a Sync Write has no status, and one lost to noise must not pass for
        done (before torque on, the servos would run to their stale goals). Raises
        :class:`BusError` starting with ``refusal`` when it still did not take."""
        wanted = dict(values)
        for _ in range(2):
            self.bus.sync_write(reg, values)
            check = self.bus.read_group(reg, list(wanted))
            wrong = [i for i in wanted if check.values.get(i) != wanted[i]]
            if not wrong:
                return
        names = {s.id: s.joint for s in self.servos}
        raise BusError(f"{refusal}: {reg.name} did not take on " + ", ".join(
            f"servo {i} (joint {names[i]!r})" if i in names else f"servo {i}" for i in wrong))

    def torque_off(self, joints: Sequence[str] | None = None) -> None:
        """Release torque on ``joints`` (all by default): they can be moved by hand. Reaches
        every servo even when one is silent (see :meth:`_set_all`)."""
        self._set_all(self.table.torque_enable, 0, [s.id for s in self.select(joints)])

    def set_watchdog(self, timeout_s: float) -> bool:
        """Arm (``timeout_s`` > 0 [s]) or disarm (0) the servos' Bus Watchdog; ``False`` when
        the family has none (Protocol 1.0). Reaches every servo even when one is silent."""
        reg = self.table.bus_watchdog
        if reg is None:
            return False
        self._set_all(reg, self.watchdog_units(timeout_s), self.ids)
        return True

    def watchdog_units(self, timeout_s: float) -> int:
        """The Bus Watchdog value [20 ms units] for ``timeout_s`` [s]: 0 disarms, else 1..127."""
        return 0 if timeout_s <= 0 else max(1, min(127, round(timeout_s / WATCHDOG_UNIT_S)))

    def arm_watchdog_all(self, timeout_s: float) -> bool:
        """Set every servo's Bus Watchdog at once (one Sync Write, so no servo is armed while the
        host still talks to the others) and read it back, sending once more if one did not take;
        ``False`` when the family has none. Raises :class:`BusError` naming the servos where it
        still did not take."""
        reg = self.table.bus_watchdog
        if reg is None:
            return False
        units = self.watchdog_units(timeout_s)
        self.sync_write_confirmed(reg, [(i, units) for i in self.ids],
                                  "Bus Watchdog not armed" if units else "Bus Watchdog not cleared")
        return True

    def read_watchdog(self) -> dict[int, int]:
        """Each answering servo's Bus Watchdog (-1 once it tripped) by ID; empty without one."""
        reg = self.table.bus_watchdog
        if reg is None:
            return {}
        return dict(self.bus.read_group(reg, self.ids, retries=0).values)

    def _set_all(self, reg: Register, value: int, ids: Sequence[int]) -> None:
        """Write ``value`` to ``reg`` on every servo of ``ids``, each confirmed by its status.

        A stop must reach every servo: the first silent servo used to raise and leave the ones
        after it armed or under torque. So every servo is written (a servo that stopped
        answering usually still obeys), and only then the first failure is raised, naming the
        others that failed too."""
        failed: list[BusError] = []
        for servo_id in ids:
            try:
                self.bus.write(servo_id, reg, value)
            except PortLost:
                raise  # nothing reaches any servo any more; the loss is the one error
            except BusError as exc:
                failed.append(exc)
        if len(failed) == 1:
            raise failed[0]
        if failed:
            raise BusError("; ".join(str(exc) for exc in failed))

    def send_goals(self, values: np.ndarray) -> np.ndarray:
        """Sync-write goals [rad or m, link order]; returns the ticks sent. A value that is not
        finite or not within the servos' tick ranges is refused
        (:class:`~robopose.errors.UnsafeCommand`, nothing sent; see :meth:`TickMap.to_ticks`)."""
        ticks = self.ticks.to_ticks(values)
        self.send_ticks(ticks)
        return ticks

    def send_ticks(self, ticks: np.ndarray) -> None:
        """Sync-write Goal Position ``ticks`` [ticks, link order] as they are (callers check)."""
        self.bus.sync_write(self.table.goal_position, zip(self.ids, np.asarray(ticks).tolist()))

    def holding_ticks(self, present: np.ndarray) -> np.ndarray:
        """The goal [ticks, link order] that holds each servo where it stands at ``present``
        [ticks]: that position, kept in the goal range."""
        ticks = self.ticks
        return np.minimum(np.maximum(np.asarray(present, dtype=np.int64), ticks.tick_low),
                          ticks.tick_high)

    def hold_at_present(self, last: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Hold every servo where it is now: Present Position read once more (a servo on its
        way to the last goal has moved on since ``last`` [ticks, link order] was read, and
        holding at that older reading would pull it back; one that does not answer holds at
        ``last``), then Goal := that position, kept in the goal range. Returns ``(present,
        goal)`` [ticks]. Raises :class:`BusError` only when the goals cannot be sent."""
        present = np.asarray(last, dtype=np.int64)
        with contextlib.suppress(BusError):
            fresh = self.read_positions(retries=0).values
            if fresh:
                present = np.array([fresh.get(i, t) for i, t in zip(self.ids, present.tolist())],
                                   dtype=np.int64)
        goal = self.holding_ticks(present)
        self.send_ticks(goal)
        return present, goal
