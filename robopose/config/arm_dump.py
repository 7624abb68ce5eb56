"""An :class:`~robopose.model.Arm` as config data and text (the layout of
:mod:`robopose.config.arm_file`): numbers rounded to 12 decimals, lists of numbers on one line.
Saving a config the user wrote goes through :mod:`robopose.config.arm_save`, which keeps their
comments and numbers and patches only what changed."""

from __future__ import annotations

import math

import yaml

from robopose.config.collision_file import collision_to_data
from robopose.model import Arm, Effector
from robopose.model.servo_registers import ServoRegisters

#: The arm config format version this robopose reads and writes.
FORMAT_VERSION = 1


def _effector_entry(effector: Effector) -> dict:
    """An effector as its config entry; ``axis`` and ``rpy`` only when it has them."""
    entry: dict = {"name": effector.name, "joint": effector.joint,
                   "point": [_number(v) for v in effector.point]}
    if effector.axis is not None:
        entry["axis"] = [_number(v) for v in effector.axis]
    if effector.rpy is not None:
        entry["rpy"] = [_number(v) for v in effector.rpy]
    return entry


def _number(value: float) -> float:
    """A float rounded to 12 decimals, so 0.1 + 0.2 is written as 0.3 (infinities kept)."""
    return float(value) if math.isinf(value) else round(float(value), 12)


class _Dumper(yaml.SafeDumper):
    """Lists of numbers on one line (``[0, 0, 1]``), everything else in block style."""


def _represent_list(dumper: yaml.SafeDumper, data: list):
    flow = all(isinstance(v, (int, float)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


def _represent_float(dumper: yaml.SafeDumper, data: float):
    if math.isinf(data):
        return dumper.represent_scalar("tag:yaml.org,2002:float", ".inf" if data > 0 else "-.inf")
    return dumper.represent_float(data)


_Dumper.add_representer(list, _represent_list)
_Dumper.add_representer(float, _represent_float)


def arm_to_data(arm: Arm) -> dict:
    """The arm as plain data in the config layout (joints always written inline)."""
    joints = []
    for joint in arm.tree.joints:
        entry: dict = {"name": joint.name}
        if joint.parent is not None:
            entry["parent"] = joint.parent
        entry["type"] = joint.kind.value
        entry["axis"] = [_number(v) for v in joint.axis]
        entry["xyz"] = [_number(v) for v in joint.origin_xyz]
        if any(joint.origin_rpy):
            entry["rpy"] = [_number(v) for v in joint.origin_rpy]
        if joint.movable:
            entry["limits"] = [float(v) for v in arm.limits_to_write(joint.name)]
        if joint.mimic is not None:
            entry["mimic"] = {"joint": joint.mimic.joint, "multiplier": _number(joint.mimic.multiplier),
                              "offset": _number(joint.mimic.offset)}
        joints.append(entry)
    data: dict = {"version": FORMAT_VERSION, "name": arm.name, "joints": joints}
    data["effectors"] = [_effector_entry(e) for e in arm.tree.effectors]
    if arm.servos:
        servos = {}
        for s in arm.servos:
            entry = {"id": s.id, "model": s.model, "direction": s.direction,
                     "offset": _number(s.offset)}
            if s.ratio != 1.0:
                entry["ratio"] = _number(s.ratio)
            if s.limits is not None:
                entry["limits"] = [_number(v) for v in s.limits]
            for key in ("max_velocity", "max_acceleration"):
                if getattr(s, key) is not None:
                    entry[key] = _number(getattr(s, key))
            if not s.registers.is_default:
                entry["registers"] = registers_to_data(s.registers)
            servos[s.joint] = entry
        data["servos"] = servos
    data["bus"] = {"port": arm.bus.port, "baudrate": arm.bus.baudrate, "protocol": arm.bus.protocol}
    if arm.mirror:
        data["mirror"] = [{"left": m.left, "right": m.right, "sign": m.sign} for m in arm.mirror]
    if arm.poses:
        data["poses"] = {name: {k: _number(v) for k, v in pose.items()} for name, pose in arm.poses}
    if arm.collision is not None:
        data["collision"] = collision_to_data(arm.collision)
    return data


def registers_to_data(registers: ServoRegisters) -> dict:
    """``servos.JOINT.registers`` as plain data (the operating mode only when recorded)."""
    data: dict = {"homing_offset": registers.homing_offset, "reverse": registers.reverse}
    if registers.operating_mode is not None:
        data["operating_mode"] = registers.operating_mode
    return data


def dump_arm(arm: Arm) -> str:
    """The arm as config text (YAML, stable key order)."""
    return yaml.dump(arm_to_data(arm), Dumper=_Dumper, sort_keys=False, allow_unicode=True,
                     width=100)
