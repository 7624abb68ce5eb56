"""An arm: the joint tree plus how its joints map onto servos and the bus they share."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from robopose.errors import ModelError, UnknownNameError
from robopose.model.bus_rates import BUS_BAUD_RATES, SDK_BAUD_RATES
from robopose.model.collision_spec import CollisionSpec
from robopose.model.pose import Pose
from robopose.model.servo_models import ServoModel, servo_model
from robopose.model.servo_registers import EXTENDED_TICKS, ServoRegisters
from robopose.model.tree import JointTree

BAUD_RATES = BUS_BAUD_RATES  # the rates a bus may be configured with [bit/s]


@dataclass(frozen=True)
class ServoSpec:
    """How one joint maps onto one servo.

    The servo's angle [rad, 0 at the model's zero tick] is
    ``direction * ratio * q + offset`` for joint value ``q`` [rad or m]. ``ratio`` is servo
    radians per joint unit (1 for a directly driven revolute joint; required for prismatic
    joints, e.g. rad per m of a rack and pinion). ``limits`` narrows the joint's limits
    [joint units]; ``max_velocity`` [unit/s] and ``max_acceleration`` [unit/s²] are caps that
    motion checks and the driver enforce. ``registers`` are the servo's own calibration
    registers the offset and direction were measured against (see
    :mod:`robopose.model.servo_registers`).
    """

    joint: str
    id: int
    model: str
    direction: int = 1
    offset: float = 0.0
    ratio: float = 1.0
    limits: tuple[float, float] | None = None
    max_velocity: float | None = None
    max_acceleration: float | None = None
    registers: ServoRegisters = field(default_factory=ServoRegisters)

    def __post_init__(self) -> None:
        who = f"servo for joint {self.joint!r}"
        if not isinstance(self.id, int) or not 0 <= self.id <= 252:
            raise ModelError(f"{who}: id must be an integer 0..252, got {self.id!r}", self.joint)
        model = servo_model(self.model)
        object.__setattr__(self, "model", model.name)
        if self.direction not in (1, -1):
            raise ModelError(f"{who}: direction must be 1 or -1, got {self.direction!r}", self.joint)
        if not math.isfinite(self.offset):
            raise ModelError(f"{who}: offset must be finite", self.joint)
        if not (math.isfinite(self.ratio) and self.ratio > 0):
            raise ModelError(f"{who}: ratio must be a positive number, got {self.ratio!r}", self.joint)
        if self.limits is not None:
            lo, hi = (float(v) for v in self.limits)
            if not lo <= hi:
                raise ModelError(f"{who}: limits {lo:g} > {hi:g}", self.joint)
            object.__setattr__(self, "limits", (lo, hi))
        for cap in ("max_velocity", "max_acceleration"):
            value = getattr(self, cap)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ModelError(f"{who}: {cap} must be a positive number, got {value!r}", self.joint)
        if model.protocol == 1 and not self.registers.is_default:
            raise ModelError(f"{who}: a {model.name} has no Homing Offset, Drive Mode or "
                             "Operating Mode registers to record", self.joint)

    @property
    def servo_model(self) -> ServoModel:
        return servo_model(self.model)

    def joint_range(self) -> tuple[float, float]:
        """The joint values [joint units] the servo can reach: its model's position range
        (centred on the zero tick; in extended position modes, the multi-turn range) mapped
        back through direction, ratio and offset."""
        model = self.servo_model
        low, high = (-EXTENDED_TICKS, EXTENDED_TICKS) if self.registers.multi_turn else \
            (model.min_tick, model.max_tick)
        lo_angle = (low - model.zero_tick) * model.rad_per_tick
        hi_angle = (high - model.zero_tick) * model.rad_per_tick
        scale = self.direction * self.ratio
        a, b = (lo_angle - self.offset) / scale, (hi_angle - self.offset) / scale
        return (min(a, b), max(a, b))

    def narrow(self, lower: float, upper: float) -> tuple[float, float]:
        """Joint limits [joint units] narrowed to what this servo can reach and to its own
        ``limits``: the limits in force for a joint with limits ``lower``..``upper``."""
        lo, hi = self.joint_range()
        if self.limits is not None:
            lo, hi = max(lo, self.limits[0]), min(hi, self.limits[1])
        return max(lo, lower), min(hi, upper)

    @property
    def velocity_cap(self) -> float:
        """The velocity cap in force [joint unit/s]: the configured one, else the model's rated speed."""
        if self.max_velocity is not None:
            return self.max_velocity
        return self.servo_model.max_speed / self.ratio


@dataclass(frozen=True)
class BusSpec:
    """The bus the servos share: ``port`` (a device path, ``sim://NAME`` or a pyserial URL;
    ``None`` means the simulated bus), ``baudrate`` [bit/s] and Dynamixel ``protocol`` (1 or 2)."""

    port: str | None = None
    baudrate: int = 1_000_000
    protocol: int = 2

    def __post_init__(self) -> None:
        if self.baudrate not in BAUD_RATES:
            why = ("is not a rate dynamixel-sdk can set" if self.baudrate not in SDK_BAUD_RATES
                   else "is not a Dynamixel rate")
            raise ModelError(
                f"baudrate {self.baudrate!r} {why}; "
                f"choose one of {', '.join(map(str, BAUD_RATES))}"
            )
        if self.protocol not in (1, 2):
            raise ModelError(f"protocol must be 1 or 2, got {self.protocol!r}")


@dataclass(frozen=True)
class MirrorPair:
    """Two joints that mirror each other: ``right = sign * left`` when a pose is mirrored."""

    left: str
    right: str
    sign: int = -1


@dataclass(frozen=True)
class Arm:
    """Everything robopose knows about one arm.

    ``tree`` carries the limits in force: each joint's own limits intersected with its servo's.
    ``written_limits`` keeps the limits as the config wrote them and those they gave in
    force when loaded, ``(joint, lower, upper, lower in force, upper in force)`` (see
    :meth:`limits_to_write`). ``poses`` are named poses from the config (``home`` and
    ``rest`` have defaults: the zero pose, and ``home``). ``source`` is the file it was
    loaded from, if any.
    """

    name: str
    tree: JointTree
    servos: tuple[ServoSpec, ...] = ()
    bus: BusSpec = field(default_factory=BusSpec)
    mirror: tuple[MirrorPair, ...] = ()
    poses: tuple[tuple[str, Pose], ...] = ()
    source: Path | None = None
    collision: CollisionSpec | None = None  # shapes, world, allowed pairs; None: not checked
    written_limits: tuple[tuple[str, float, float, float, float], ...] = field(
        default=(), compare=False)

    def __post_init__(self) -> None:
        if self.collision is not None:
            self.collision.check(self.tree)
        ids: dict[int, str] = {}
        joints: set[str] = set()
        for servo in self.servos:
            if servo.joint not in self.tree:
                raise UnknownNameError("joint", servo.joint, self.tree.names)
            if servo.joint in joints:
                raise ModelError(f"joint {servo.joint!r} has two servos", servo.joint)
            joints.add(servo.joint)
            if servo.id in ids:
                raise ModelError(
                    f"servo id {servo.id} is used by joints {ids[servo.id]!r} and {servo.joint!r}",
                    servo.joint,
                )
            ids[servo.id] = servo.joint
            if servo.servo_model.protocol != self.bus.protocol:
                raise ModelError(
                    f"servo {servo.id} ({servo.model}) speaks protocol "
                    f"{servo.servo_model.protocol}, the bus is protocol {self.bus.protocol}",
                    servo.joint,
                )
        for pair in self.mirror:
            for name in (pair.left, pair.right):
                if name not in self.tree:
                    raise UnknownNameError("joint", name, self.tree.names)

    def servo(self, joint: str) -> ServoSpec | None:
        """The servo driving ``joint``, or ``None`` for a joint without one."""
        return self._servo_of.get(joint)

    @cached_property
    def _servo_of(self) -> dict[str, ServoSpec]:
        return {servo.joint: servo for servo in self.servos}

    @cached_property
    def _written_of(self) -> dict[str, tuple[float, float, float, float]]:
        return {name: (lower, upper, loaded_lower, loaded_upper)
                for name, lower, upper, loaded_lower, loaded_upper in self.written_limits}

    def limits_to_write(self, joint: str) -> tuple[float, float]:
        """The limits a config gives ``joint`` [rad or m]: each bound as it was loaded while
        the bound in force is still what it gave at load, or what it gives under the joint's
        servo as it is now; else (the bound was changed) the bound in force. So a save writes
        ``3.14159`` as the user did, not the ``3.1400586728019073`` a servo's reach narrows
        it to."""
        own = self.tree.joint(joint)  # its own limits: a mimic leader's are narrowed in the tree only
        in_force = (float(own.lower), float(own.upper))
        if joint not in self._written_of:
            return in_force
        lower, upper, loaded_lower, loaded_upper = self._written_of[joint]
        servo = self.servo(joint)
        narrowed = servo.narrow(lower, upper) if servo is not None else (lower, upper)
        return (  # each bound on its own: changing one keeps the other as written
            lower if in_force[0] in (narrowed[0], loaded_lower) else in_force[0],
            upper if in_force[1] in (narrowed[1], loaded_upper) else in_force[1])

    def named_pose(self, name: str) -> Pose:
        """A named pose from the config; ``home`` defaults to the zero pose, ``rest`` to home."""
        table = dict(self.poses)
        if name in table:
            return table[name]
        if name == "home":
            return self.tree.zero_pose()
        if name == "rest":
            return self.named_pose("home")
        raise UnknownNameError("pose", name, sorted({*table, "home", "rest"}))

    def mirrored(self, pose: Pose) -> Pose:
        """``pose`` with each mirror pair swapped (values multiplied by the pair's sign)."""
        values = {}
        for pair in self.mirror:
            values[pair.right] = pair.sign * pose[pair.left]
            values[pair.left] = pair.sign * pose[pair.right]
        return pose.replace(values).clip(self.tree)
