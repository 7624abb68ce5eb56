"""One simulated servo: its register image, the checks a write must pass, and its motion.

The image holds the control table bytes exactly as the host reads them. Items the servo itself
produces (Present Position, Moving, ...) are refreshed from the physical state by
:meth:`SimServo.advance`, so a read always sees the state at the bus's current time.
Position state is kept in the motor's own frame (``shaft``, ticks, multi-turn); Present Position
is ``shaft`` (or its mirror under Drive Mode bit 0) plus Homing Offset.
"""

from __future__ import annotations

from robopose.model.servo_models import ServoModel
from robopose.sim import checks, indirect, motion, physics, publish
from robopose.sim.status import HardwareError, Result
from robopose.sim.tables import ControlTable, Item, control_table

X_BAUD = {0: 9600, 1: 57600, 2: 115200, 3: 1_000_000, 4: 2_000_000, 5: 3_000_000,
          6: 4_000_000, 7: 4_500_000}


def x_baud_code(baudrate: int) -> int:
    for code, rate in X_BAUD.items():
        if rate == baudrate:
            return code
    raise ValueError(f"{baudrate} bit/s is not an X-series rate; choose one of {sorted(X_BAUD.values())}")


def ax_baud_code(baudrate: int) -> int:
    return max(0, min(254, round(2_000_000 / baudrate) - 1))


class SimServo:
    """A servo of ``model`` with ``id``, listening at ``baudrate`` [bit/s].

    ``position`` is the initial Present Position [ticks] (default: the model's zero tick) and
    ``goal`` the Goal Position left in RAM (default: equal to ``position``).

    :mod:`robopose.sim.physics` and :mod:`robopose.sim.publish` work through a small public
    part: ``shaft`` and ``state`` (the physical state), :meth:`direction`,
    :meth:`present_from_shaft` and :meth:`shaft_from_present` (the servo's frame), ``move_limits``
    (the move under way), ``stale`` (the published items lag the physical state),
    ``inputs_cache`` and ``heat_debt`` (physics' own bookkeeping, kept per servo).
    """

    def __init__(self, model: str, id: int = 1, *, baudrate: int | None = None,
                 position: int | None = None, goal: int | None = None) -> None:
        self.table: ControlTable = control_table(model)
        self.model: ServoModel = self.table.model
        self.is_ax = self.model.protocol == 1
        self.image = self.table.initial_image()
        # name → (start, end, signed, mask): the hot path of every register access
        self._slots = {i.name: (i.address, i.end, i.signed, (1 << (8 * i.size)) - 1)
                       for i in self.table.items}
        # one-byte items read on every packet, by address
        self._at = {i.name: i.address for i in self.table.items if i.size == 1}
        # items below the first one the servo publishes are the host's; ``version`` counts
        # their changes
        self.inputs_end = min(i.address for i in self.table.items if i.name in publish.PUBLISHED)
        self._goal_item = self.table["Goal Position"]
        self.goal_slot = slice(self._goal_item.address, self._goal_item.end)
        present = self.table["Present Position"]
        self._present_slot = slice(present.address, present.end)
        self._present_size, self._present_mask = present.size, (1 << (8 * present.size)) - 1
        self.version = 0
        # What robopose.sim.physics works with (the rest is the servo's own):
        self.stale = False  # published items lag the physical state until the next read
        self._published: object = None  # what the published items were computed from
        self._published_values: dict[str, int] | None = None
        self._writer: tuple | None = None  # see publish.writer
        self._frame_cache: tuple[int, tuple[int, int]] | None = None
        self.inputs_cache: tuple | None = None  # physics.inputs' memo, keyed on version
        self.heat_debt = 0.0  # [s] not yet integrated into the temperature
        self._hears_cache: tuple[int, float, bool] = (-1, 0.0, False)
        self._eeprom_defaults = bytes(self.image)
        self.indirect = indirect.data_map(self)  # Indirect Data address → its pointer
        self.indirect_span = (min(self.indirect), max(self.indirect)) if self.indirect else None
        self.set("ID", id)
        if baudrate is not None:
            self.set("Baud Rate", ax_baud_code(baudrate) if self.is_ax else x_baud_code(baudrate))
        self.time = 0.0
        self.supply_voltage = self.model.nominal_voltage  # [V]; change it to provoke errors
        self.temperature = physics.AMBIENT + 3.0  # [°C]
        self.hardware_error = HardwareError.NONE
        self.registered: tuple[int, bytes] | None = None
        self.last_contact = 0.0
        self.move_limits: motion.Limits | None = None  # the move under way, planned by physics
        start = self.model.zero_tick if position is None else position
        self.shaft = 0.0
        self.state = motion.State(0.0)
        self._place(start)
        self.set("Goal Position", start if goal is None else goal)
        self._publish()

    # ----------------------------------------------------------------- plain register access
    def get(self, name: str) -> int:
        """The value of item ``name`` (no checks, no side effects)."""
        try:
            start, end, signed, _ = self._slots[name]
        except KeyError:
            self.table[name]  # raises UnknownNameError listing the items
            raise
        if self.stale and start >= self.inputs_end:
            self._publish()
        return int.from_bytes(self.image[start:end], "little", signed=signed)

    def set(self, name: str, value: int) -> None:
        """Store ``value`` in item ``name`` without any checks (tests, power-up, the servo)."""
        try:
            start, end, _, mask = self._slots[name]
        except KeyError:
            self.table[name]
            raise
        self.image[start:end] = (int(value) & mask).to_bytes(end - start, "little")
        if start < self.inputs_end:
            self.version += 1

    def turn_by_hand(self, present: int) -> None:
        """Turn the horn by hand until Present Position reads ``present`` [ticks], as a person
        posing a limp arm does (no limit registers stop a hand); the servo is then at rest there."""
        self._place(int(present))

    def has(self, name: str) -> bool:
        return name in self.table

    @property
    def id(self) -> int:
        return self.image[self._at["ID"]]

    @property
    def baudrate(self) -> int:
        code = self.image[self._at["Baud Rate"]]
        return round(2_000_000 / (code + 1)) if self.is_ax else X_BAUD[code]

    def hears(self, baudrate: float) -> bool:
        """Whether a host at ``baudrate`` is understood (UARTs tolerate about 3 %)."""
        cached = self._hears_cache
        if cached[0] != self.version or cached[1] != baudrate:
            cached = (self.version, baudrate, abs(baudrate / self.baudrate - 1.0) < 0.03)
            self._hears_cache = cached
        return cached[2]

    @property
    def protocol(self) -> int:
        at = self._at.get("Protocol Type")
        return self.model.protocol if at is None else self.image[at]

    @property
    def return_delay(self) -> float:
        """Return Delay Time [s] (2 µs per unit)."""
        return self.image[self._at["Return Delay Time"]] * 2e-6

    @property
    def status_return_level(self) -> int:
        return self.image[self._at["Status Return Level"]]

    @property
    def torque(self) -> bool:
        return self.image[self._at["Torque Enable"]] == 1

    @property
    def present_position(self) -> int:
        return self.get("Present Position")

    # ----------------------------------------------------------------- host access with checks
    def read(self, address: int, length: int) -> tuple[Result, bytes]:
        if length <= 0:
            return Result.DATA_LENGTH, b""
        if address + length > self.table.size:
            return Result.ACCESS, b""
        if self._indirect(address, length):
            if self.stale:
                self._publish()
            return Result.OK, indirect.read(self, address, bytes(self.image[address:address + length]))
        if self.stale:
            if address == self._present_slot.start and length == self._present_size:
                # the read of every control cycle: Present Position alone, refreshed alone
                self.image[self._present_slot] = (
                    self.present_from_shaft(self.shaft) & self._present_mask
                ).to_bytes(length, "little")
            else:
                self._publish()
        return Result.OK, bytes(self.image[address:address + length])

    def check_write(self, address: int, data: bytes) -> tuple[Result, list[tuple[Item, int]]]:
        """Validate a write of ``data`` at ``address``; the items and values it would store."""
        if self._indirect(address, len(data)):
            return indirect.runs(self, address, data)[0], []
        return checks.check_write(self, address, data)

    def write(self, address: int, data: bytes) -> Result:
        if self._indirect(address, len(data)):
            result, pieces = indirect.runs(self, address, data)
            for start, chunk in pieces:
                self.write(start, chunk)
            return result
        result, values = self.check_write(address, data)
        if result is Result.OK:
            self._apply(address, data, values)
        return result

    def reg_write(self, address: int, data: bytes) -> Result:
        result, _ = self.check_write(address, data)
        if result is Result.OK:
            self.registered = (address, bytes(data))
            self.set("Registered" if self.is_ax else "Registered Instruction", 1)
        return result

    def action(self) -> Result:
        if self.registered is None:
            return Result.INSTRUCTION
        address, data = self.registered
        self.registered = None
        self.set("Registered" if self.is_ax else "Registered Instruction", 0)
        return self.write(address, data)

    def reboot(self) -> None:
        """Restart: RAM back to its initial values, errors cleared, position within one turn."""
        self.hardware_error = HardwareError.NONE
        present = self.present_from_shaft(self.shaft)
        defaults = self.table.initial_image()
        for item in self.table.items:
            if not item.eeprom:
                self.image[item.address:item.end] = defaults[item.address:item.end]
        self.version += 1
        self.registered = None
        self.move_limits = None
        self._place(present % self.model.ticks if not self.is_ax else present)
        self.set("Goal Position", self.present_position)
        self.state = motion.State(self.shaft)
        self._publish()

    def factory_reset(self, option: int) -> Result:
        """0xFF everything, 0x01 all but ID, 0x02 all but ID and baud rate (Protocol 1.0: all)."""
        keep = {0x01: ("ID",), 0x02: ("ID", "Baud Rate")}.get(option, ())
        if option not in (0x01, 0x02, 0xFF) and not self.is_ax:
            return Result.DATA_RANGE
        kept = {name: self.get(name) for name in keep}
        self.image[:] = self._eeprom_defaults
        self.image[self.table["ID"].address] = 1
        self.version += 1
        for name, value in kept.items():
            self.set(name, value)
        self.reboot()
        return Result.OK

    def clear_multi_turn(self) -> Result:
        if not self.state.at_rest:
            return Result.RESULT_FAIL
        self._place(self.present_position % self.model.ticks)
        self.set("Goal Position", self.present_position)
        self.state = motion.State(self.shaft)
        self._publish()
        return Result.OK

    def trip(self, error: HardwareError) -> None:
        """A hardware error happens; if Shutdown masks it, torque goes off until reboot."""
        self.hardware_error |= error
        if not self.is_ax:
            self.set("Hardware Error Status", int(self.hardware_error))
        if int(error) & self.get("Shutdown"):
            self.set("Torque Enable", 0)
            self.state = motion.State(self.shaft)

    @property
    def shut_down(self) -> bool:
        return bool(int(self.hardware_error) & self.get("Shutdown"))

    # ----------------------------------------------------------------- internals
    def _apply(self, address: int, data: bytes, values: list[tuple[Item, int]]) -> None:
        if len(values) == 1 and values[0][0] is self._goal_item:
            # a goal alone: read fresh at every step, so no cache needs invalidating
            self.image[self.goal_slot] = data
            if self.move_limits is not None or physics.inputs(self).time_based:
                self.move_limits = self._plan_move()
            return
        shutdown = self.shut_down
        self.image[address:address + len(data)] = data
        names = {item.name for item, _ in values}
        self.version += 1
        if "Torque Enable" in names and shutdown:
            self.set("Torque Enable", 0)  # only a reboot brings torque back
        if "Torque Enable" in names and not self.torque:
            self.state = motion.State(self.shaft)
        if "Goal Position" in names:
            self.move_limits = self._plan_move()
        if "Homing Offset" in names or "Drive Mode" in names:
            self._publish()

    def _indirect(self, address: int, length: int) -> bool:
        """Whether bytes ``address .. address+length-1`` touch Indirect Data."""
        span = self.indirect_span
        return span is not None and address <= span[1] and address + length > span[0]

    def _frame(self) -> tuple[int, int]:
        """(direction, shift): Present Position = direction * shaft + shift [ticks]."""
        cached = self._frame_cache
        if cached is not None and cached[0] == self.version:
            return cached[1]
        if self.is_ax:
            frame = (1, 0)
        elif self.get("Drive Mode") & 1:  # reverse: mirrored around the turn
            frame = (-1, self.model.ticks + self.get("Homing Offset"))
        else:
            frame = (1, self.get("Homing Offset"))
        self._frame_cache = (self.version, frame)
        return frame

    def direction(self) -> int:
        """+1, or -1 when Drive Mode reverses the servo's frame against its shaft."""
        return self._frame()[0]

    def present_from_shaft(self, shaft: float) -> int:
        """The Present Position [ticks] at shaft angle ``shaft`` [ticks from the shaft's zero]:
        Drive Mode's direction and the Homing Offset applied."""
        direction, shift = self._frame()
        return round(direction * shaft + shift)

    def shaft_from_present(self, present: float) -> float:
        """The shaft angle [ticks] where the servo reports ``present`` [ticks]."""
        direction, shift = self._frame()
        return direction * (present - shift)

    def _place(self, present: int) -> None:
        self.shaft = self.shaft_from_present(present)
        self.state = motion.State(self.shaft)
        self._publish()

    # motion and the items the servo publishes live in robopose.sim.physics
    def _plan_move(self) -> motion.Limits | None:
        return physics.plan_move(self)

    def advance(self, t: float) -> None:
        """Move the physical state on to bus time ``t`` [s] and refresh the published items."""
        physics.advance(self, t)

    def _publish(self) -> None:
        publish.publish(self)
