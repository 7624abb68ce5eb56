"""Arms with a known 'true' calibration for the calibration tests: how each servo is really
mounted (offset, direction), so simulated servos can be turned by hand to a joint value."""

from __future__ import annotations

import shutil
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from robopose.drivers.units import joint_to_ticks_exact
from robopose.model import Arm, ServoSpec

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"


@dataclass
class Truth:
    """The physical mounting of each servo of ``arm`` (``specs`` by joint), in the servo's
    plain frame (Homing Offset 0, not reversed)."""

    arm: Arm
    specs: dict[str, ServoSpec]

    def ticks(self, joint: str, q: float) -> int:
        spec = self.specs[joint]
        return round(joint_to_ticks_exact(q, spec, spec.servo_model))

    def span(self, joint: str) -> tuple[float, float]:
        """The joint's limits, within what its true mounting lets the servo reach (a tick in)."""
        spec = self.specs[joint]
        i = self.arm.tree.index(joint)
        lo, hi = spec.joint_range()
        tick = spec.servo_model.rad_per_tick / spec.ratio
        return (max(float(self.arm.tree.lower[i]), lo + tick), min(float(self.arm.tree.upper[i]), hi - tick))


def truth_for(arm: Arm, seed: int) -> Truth:
    """Random mountings: offsets within ±0.15 rad of servo rotation, some servos reversed."""
    rng = np.random.default_rng(seed)
    specs = {}
    for spec in arm.servos:
        specs[spec.joint] = replace(spec, offset=float(rng.uniform(-0.15, 0.15)),
                                    direction=int(rng.choice([-1, 1])))
    return Truth(arm, specs)


def copy_config(name: str, folder: Path) -> Path:
    """A bundled config copied into ``folder`` (its URDF too, when it names one)."""
    target = folder / name
    shutil.copy(CONFIGS / name, target)
    for urdf in CONFIGS.glob("*.urdf"):
        shutil.copy(urdf, folder / urdf.name)
    return target


def comment_lines(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if line.strip().startswith("#")]
