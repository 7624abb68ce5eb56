"""Facts about the servo models robopose knows, shared by the config, the driver and the sim.

Figures are from the ROBOTIS e-Manual. Positions are in encoder ticks; ``zero_tick`` is the
tick that robopose (like dynamixel-sdk's model files) calls 0 rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robopose.errors import UnknownNameError


@dataclass(frozen=True)
class ServoModel:
    """One Dynamixel model.

    ``ticks`` positions span ``span`` [rad] (a full turn for X series, 300° for AX-12A);
    ``max_speed`` is the rated no-load speed [rad/s] at the nominal voltage.
    """

    name: str
    number: int
    protocol: int
    ticks: int
    span: float
    zero_tick: int
    max_speed: float
    nominal_voltage: float

    @property
    def rad_per_tick(self) -> float:
        """Angle of one encoder step [rad]. X series: 2π/4096; AX-12A: 300°/1023."""
        steps = self.ticks if self.span >= 2 * math.pi - 1e-9 else self.ticks - 1
        return self.span / steps

    @property
    def min_tick(self) -> int:
        return 0

    @property
    def max_tick(self) -> int:
        return self.ticks - 1


def _rpm(value: float) -> float:
    return value * 2 * math.pi / 60


SERVO_MODELS: dict[str, ServoModel] = {
    m.name: m
    for m in (
        ServoModel("XL430-W250", 1060, 2, 4096, 2 * math.pi, 2048, _rpm(57), 11.1),
        ServoModel("XM430-W350", 1020, 2, 4096, 2 * math.pi, 2048, _rpm(46), 12.0),
        ServoModel("XL330-M288", 1200, 2, 4096, 2 * math.pi, 2048, _rpm(103), 5.0),
        ServoModel("AX-12A", 12, 1, 1024, math.radians(300), 512, _rpm(59), 12.0),
    )
}

MODELS_BY_NUMBER: dict[int, ServoModel] = {m.number: m for m in SERVO_MODELS.values()}


def servo_model(name: str) -> ServoModel:
    """The model called ``name`` (case-insensitive, e.g. ``"xm430-w350"``)."""
    for key, model in SERVO_MODELS.items():
        if key.lower() == name.lower():
            return model
    raise UnknownNameError("servo model", name, SERVO_MODELS)
