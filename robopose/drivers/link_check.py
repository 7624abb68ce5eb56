"""The connect check of an :class:`~robopose.drivers.link.ArmLink`: every configured servo
pinged, its model number compared with the config, its position limits, operating mode and
calibration registers read; anything missing or mismatched is reported in one
:class:`~robopose.errors.ServoMismatch` and nothing is written. The config's ``direction`` and ``offset`` are
measured in the frame of the servo's own calibration registers (Homing Offset, Drive Mode's
reverse bit), which the config records; :func:`~robopose.drivers.calibration_check.
calibration_problem` refuses a servo holding other values. The limits in force are the
tree's (already narrowed by the config's servo limits) intersected with the servo's own
Min/Max Position Limit registers (extended position modes ignore those registers).
"""

from __future__ import annotations

from dataclasses import dataclass

from robopose.drivers.calibration_check import calibration_problem
from robopose.drivers.registers import (
    EXTENDED_RANGE,
    OPERATING_MODE_NAMES,
    POSITION_MODE,
    POSITION_MODES,
    RegisterTable,
    register_table,
)
from robopose.drivers.servo_bus import ServoBus
from robopose.drivers.units import intersect, joint_range_to_ticks, ticks_range_to_joint
from robopose.errors import BusError, PortLost, ServoMismatch
from robopose.model import Arm, ServoModel, ServoSpec
from robopose.model.servo_models import MODELS_BY_NUMBER


@dataclass(frozen=True)
class ServoLink:
    """One connected servo: its spec and model, where its joint sits in the tree (``index``),
    the limits in force [rad or m], the goal range they allow [ticks] and the goal range the
    servo itself accepts (``hard_low``/``hard_high`` [ticks]: its position limit registers, or
    the extended range in modes 4 and 5)."""

    spec: ServoSpec
    model: ServoModel
    table: RegisterTable
    index: int
    lower: float
    upper: float
    tick_low: int
    tick_high: int
    operating_mode: int
    firmware: int
    hard_low: int
    hard_high: int

    @property
    def id(self) -> int:
        return self.spec.id

    @property
    def joint(self) -> str:
        return self.spec.joint


def _model_name(number: int) -> str:
    model = MODELS_BY_NUMBER.get(number)
    return model.name if model else f"model {number}"


def check_servos(arm: Arm, bus: ServoBus) -> tuple[ServoLink, ...]:
    """Ping every configured servo of ``arm`` on ``bus`` (connected), compare model numbers and
    inspect each (:func:`inspect_servo`); the links in tree order. Raises
    :class:`ServoMismatch` listing every problem at once. Writes nothing."""
    specs = sorted(arm.servos, key=lambda s: s.id)
    found: list[tuple[int, str]] = []
    problems: list[str] = []
    pings = {}
    for spec in specs:
        answer = bus.ping(spec.id)
        if answer is None:
            problems.append(f"id {spec.id} ({spec.model}, joint {spec.joint}): no reply")
            continue
        pings[spec.id] = answer
        found.append((spec.id, _model_name(answer.model_number)))
        expected = spec.servo_model.number
        if answer.model_number != expected:
            problems.append(f"id {spec.id} (joint {spec.joint}): expected {spec.model} "
                            f"(model {expected}), found {_model_name(answer.model_number)} "
                            f"(model {answer.model_number})")
    links: list[ServoLink] = []
    if not problems:
        for spec in specs:
            link = inspect_servo(arm, bus, spec, pings[spec.id].firmware, problems)
            if link is not None:
                links.append(link)
    if problems:
        raise ServoMismatch([(s.id, s.model) for s in specs], found, problems)
    links.sort(key=lambda s: s.index)
    return tuple(links)


def inspect_servo(arm: Arm, bus: ServoBus, spec: ServoSpec, firmware: int,
                  problems: list[str]) -> ServoLink | None:
    """The link of one servo that answered its ping: its limits, operating mode and calibration
    registers read and checked; ``None`` (the problem added to ``problems``) when it cannot be
    driven."""
    model = spec.servo_model
    table = register_table(model)
    who = f"id {spec.id} (joint {spec.joint})"
    try:
        low = bus.read(spec.id, table.min_position)
        high = bus.read(spec.id, table.max_position)
        mode = POSITION_MODE
        if table.operating_mode is not None:
            mode = bus.read(spec.id, table.operating_mode)
        calibrated = calibration_problem(bus, spec, table, mode, arm.source)
    except PortLost:
        raise  # no servo can answer now: not a mismatch of this one
    except BusError as exc:
        problems.append(f"{who}: {exc}")
        return None
    if calibrated:
        problems.append(f"{who}: {calibrated}")
        return None
    if table.operating_mode is None and low == 0 and high == 0:
        problems.append(f"{who}: in wheel mode (both angle limits 0); robopose needs joint mode")
        return None
    if mode not in POSITION_MODES:
        name = OPERATING_MODE_NAMES.get(mode, str(mode))
        problems.append(f"{who}: operating mode {name}; robopose needs position control (3, 4 or 5)")
        return None
    tree = arm.tree
    index = tree.index(spec.joint)
    tree_range = (float(tree.lower[index]), float(tree.upper[index]))
    if mode == POSITION_MODE or table.operating_mode is None:
        servo_range = ticks_range_to_joint(low, high, spec, model)
        span = intersect(tree_range, servo_range)
        if span is None:
            problems.append(f"{who}: the servo's position limits {low}..{high} ticks "
                            f"({servo_range[0]:+.4g}..{servo_range[1]:+.4g}) do not overlap the "
                            f"joint's limits {tree_range[0]:+.4g}..{tree_range[1]:+.4g}")
            return None
        tick_low, tick_high = joint_range_to_ticks(*span, spec, model)
        tick_low, tick_high = max(tick_low, low), min(tick_high, high)
        hard = (low, high)
    else:  # extended modes ignore the limit registers
        span = tree_range
        tick_low, tick_high = joint_range_to_ticks(*span, spec, model)
        hard = EXTENDED_RANGE
    return ServoLink(spec, model, table, index, span[0], span[1], tick_low, tick_high, mode,
                     firmware, *hard)

