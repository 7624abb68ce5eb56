"""Joint values [rad or m] ↔ servo positions [ticks]: the one statement of the conversion,
shared by the driver and the simulator.

A servo's angle [rad, 0 at the model's zero tick] is ``direction·ratio·q + offset`` for joint
value ``q`` (see :class:`robopose.model.ServoSpec`); its position is
``zero_tick + angle / rad_per_tick`` ticks. As a line: ``ticks = bias + scale·q``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robopose.model.arm import ServoSpec
    from robopose.model.servo_models import ServoModel

__all__ = ["joint_to_ticks_exact", "tick_line", "ticks_to_joint"]


def tick_line(spec: ServoSpec, model: ServoModel) -> tuple[float, float]:
    """``(scale, bias)`` of the servo's position ``bias + scale·q`` [ticks] at joint value ``q``:
    ``scale`` [ticks per rad or m], ``bias`` [ticks]."""
    rad = model.rad_per_tick
    return spec.direction * spec.ratio / rad, model.zero_tick + spec.offset / rad


def joint_to_ticks_exact(value: float, spec: ServoSpec, model: ServoModel) -> float:
    """The servo position [ticks, not rounded] for joint value ``value`` [rad or m]."""
    scale, bias = tick_line(spec, model)
    return bias + scale * value


def ticks_to_joint(ticks: float, spec: ServoSpec, model: ServoModel) -> float:
    """The joint value [rad or m] at servo position ``ticks``."""
    scale, bias = tick_line(spec, model)
    return (ticks - bias) / scale
