"""Guided calibration as a state machine: zero pose, range of motion, direction.

:class:`CalibrationSession` holds the steps and the bus reads; it prints nothing and waits for
nothing, so the terminal (``robopose calibrate``) and the editor's hardware panel drive the
same code::

    session = CalibrationSession(arm, bus, margin=math.radians(2))
    session.begin()                 # ping, read registers and torque, torque off
    session.capture_zero()          # the arm held in its zero pose
    while person_moves_joints:
        session.sample()            # as often as possible while each joint goes end to end
    session.finish_range()          # CalibrationError names joints that did not move
    session.capture_direction()     # after each joint moved a little in its positive sense
    changes = session.result()      # one SpecChange per servo: offset, direction, limits, registers
    session.close()                 # torque back as it was (also after an abort)

Offsets come from the zero pose (``offset = (P₀ − zero_tick)·rad_per_tick``), directions from
the sign of each joint's move after :meth:`finish_range`, limits from the extremes sampled in
the range step, each end pulled in by ``margin`` [rad of servo rotation]. The calibration is
taken in the servo's present frame, so its registers (Homing Offset, reverse bit, operating
mode) are recorded with it. Nothing is written to the servos, only read.
"""

from __future__ import annotations

import math
from dataclasses import replace
from enum import Enum

import numpy as np

from robopose.drivers.calibration_check import read_registers
from robopose.drivers.calibration_frames import OFFSET_DECIMALS, SpecChange, TorqueHold, connect_servos
from robopose.drivers.registers import RegisterTable
from robopose.drivers.servo_bus import ServoBus
from robopose.errors import RoboposeError, ServoTimeout
from robopose.model import Arm, Joint, JointKind, ServoSpec
from robopose.model.servo_registers import ServoRegisters

MIN_DIRECTION_MOVE = math.radians(2.0)  # [rad of servo rotation] a move that shows a direction
MIN_RANGE = math.radians(4.0)  # [rad of servo rotation] a range step that moved the joint
LIMIT_DECIMALS = 4  # [rad or m] limits are written rounded inward to this many decimals


class CalibrationError(RoboposeError):
    """A step that cannot complete as done (a joint that did not move); the session stays at
    the step so the person can do it again."""


class Step(Enum):
    IDLE = "idle"
    ZERO = "zero pose"
    RANGE = "range of motion"
    DIRECTION = "direction"
    DONE = "done"
    CLOSED = "closed"


def positive_sense(joint: Joint) -> str:
    """How joint ``joint`` moves in its positive direction, in words."""
    axis = ", ".join(f"{v:g}" for v in joint.axis)
    if joint.kind is JointKind.PRISMATIC:
        return f"slide it along +[{axis}] of its own frame"
    return (f"turn it counter-clockwise as seen looking back from the tip of its axis [{axis}] "
            "(right-hand rule: thumb along the axis, fingers curl the positive way)")


class CalibrationSession:
    """One guided calibration of ``arm``'s servos on ``bus`` (connected or not);
    ``margin`` [rad of servo rotation] pulls each sampled limit in."""

    def __init__(self, arm: Arm, bus: ServoBus, margin: float = 0.0) -> None:
        if not (math.isfinite(margin) and margin >= 0):
            raise CalibrationError(f"margin must be a finite angle ≥ 0, got {margin!r}")
        self.arm, self.bus, self.margin = arm, bus, margin
        self.specs: list[ServoSpec] = sorted(arm.servos, key=lambda s: s.id)
        self.step = Step.IDLE
        self._hold: TorqueHold | None = None
        self._table: RegisterTable | None = None
        self.registers: dict[int, ServoRegisters] = {}
        self.zero: np.ndarray | None = None  # [ticks] per servo, in self.specs order
        self.low: np.ndarray | None = None
        self.high: np.ndarray | None = None
        self.reference: np.ndarray | None = None
        self.directions: dict[str, int] = {}
        self.unmoved: list[str] = []  # joints whose direction was kept (they did not move)

    # ------------------------------------------------------------------ reads
    def read_ticks(self) -> np.ndarray:
        """Present Position of every servo [ticks, in :attr:`specs` order]."""
        table = self._table
        assert table is not None, "begin() first"
        result = self.bus.read_group(table.present_position, [s.id for s in self.specs])
        if result.missing:
            spec = next(s for s in self.specs if s.id == result.missing[0])
            raise ServoTimeout(spec.id, f"reading Present Position of joint {spec.joint!r}")
        return np.array([result.values[s.id] for s in self.specs], dtype=np.int64)

    def _expect(self, *steps: Step) -> None:
        if self.step not in steps:
            raise CalibrationError(f"calibration is at step '{self.step.value}'; this needs "
                                   + " or ".join(f"'{s.value}'" for s in steps))

    # ------------------------------------------------------------------ steps
    def begin(self) -> None:
        """Connect, check every servo's model, read its registers, and turn torque off."""
        self._expect(Step.IDLE)
        self._table = connect_servos(self.arm, self.bus)
        for spec in self.specs:
            self.registers[spec.id] = read_registers(self.bus, spec.id, self._table)
        self._hold = TorqueHold(self.bus, self._table, [s.id for s in self.specs])
        self.step = Step.ZERO

    def capture_zero(self) -> np.ndarray:
        """The arm is in its zero pose: every joint's offset comes from here. Returns the ticks."""
        self._expect(Step.ZERO)
        self.zero = self.read_ticks()
        self.low, self.high = self.zero.copy(), self.zero.copy()
        self.step = Step.RANGE
        return self.zero

    def sample(self) -> np.ndarray:
        """One reading while the person moves the joints end to end; returns the ticks."""
        self._expect(Step.RANGE)
        assert self.low is not None and self.high is not None
        ticks = self.read_ticks()
        np.minimum(self.low, ticks, out=self.low)
        np.maximum(self.high, ticks, out=self.high)
        return ticks

    def range_ticks(self) -> dict[str, tuple[int, int]]:
        """The extremes sampled so far [ticks] by joint."""
        assert self.low is not None and self.high is not None
        return {s.joint: (int(lo), int(hi)) for s, lo, hi in zip(self.specs, self.low, self.high)}

    def finish_range(self) -> None:
        """End the range step (one last sample); the position now is the direction step's start.
        Raises :class:`CalibrationError` naming the joints that barely moved."""
        self.sample()
        assert self.low is not None and self.high is not None
        needed = MIN_RANGE + 2 * self.margin  # [rad of servo rotation] a range left after the margin
        small = [s.joint for s, lo, hi in zip(self.specs, self.low, self.high)
                 if (hi - lo) * s.servo_model.rad_per_tick < needed]
        if small:
            raise CalibrationError("these joints did not move through a range (at least "
                                   f"{math.degrees(needed):.0f}° with the "
                                   f"margin): {', '.join(small)}; move each from end to end")
        self.reference = self.read_ticks()
        self.step = Step.DIRECTION

    def capture_direction(self) -> dict[str, int]:
        """Each joint was moved a little in its positive sense: direction = the sign of its move
        in ticks. A joint that moved less than 2° keeps the config's direction (listed in
        :attr:`unmoved`). Returns the directions by joint."""
        self._expect(Step.DIRECTION)
        assert self.reference is not None
        moved = self.read_ticks() - self.reference
        self.directions, self.unmoved = {}, []
        for spec, delta in zip(self.specs, moved):
            if abs(int(delta)) * spec.servo_model.rad_per_tick < MIN_DIRECTION_MOVE:
                self.directions[spec.joint] = spec.direction
                self.unmoved.append(spec.joint)
            else:
                self.directions[spec.joint] = 1 if delta > 0 else -1
        self.step = Step.DONE
        return self.directions

    def result(self) -> list[SpecChange]:
        """The new calibration of every servo (offset, direction, limits, registers)."""
        self._expect(Step.DONE)
        assert self.zero is not None and self.low is not None and self.high is not None
        changes = []
        for k, spec in enumerate(self.specs):
            model = spec.servo_model
            step = model.rad_per_tick
            offset = round((int(self.zero[k]) - model.zero_tick) * step, OFFSET_DECIMALS)
            direction = self.directions[spec.joint]
            scale = direction * spec.ratio
            ends = sorted(((int(t) - model.zero_tick) * step - offset) / scale
                          for t in (self.low[k], self.high[k]))
            pull = self.margin / spec.ratio
            scale_10 = 10 ** LIMIT_DECIMALS
            lo = math.ceil((ends[0] + pull) * scale_10) / scale_10
            hi = math.floor((ends[1] - pull) * scale_10) / scale_10
            lo, hi = min(lo, 0.0), max(hi, 0.0)  # the zero pose was inside the range
            after = replace(spec, offset=offset, direction=direction, limits=(lo, hi),
                            registers=self.registers[spec.id].as_recorded())
            changes.append(SpecChange(spec, after))
        return changes

    def close(self) -> list[str]:
        """Torque back on where it was on before :meth:`begin` (after a finish or an abort);
        returns a line per servo it could not restore. Safe to call at any step, and twice."""
        problems: list[str] = []
        if self._hold is not None:
            problems = self._hold.restore()
            self._hold = None
        self.step = Step.CLOSED
        return problems
