"""The servo-side calibration a config was taken against: Homing Offset, reverse, operating mode.

A Dynamixel X-series servo can carry a calibration of its own (what LeRobot writes): Present
Position = actual position + Homing Offset, mirrored when Drive Mode's reverse bit is set, and
in extended position mode (4) or current-based position mode (5) positions run past one turn.
A config's ``offset`` and ``direction`` are measured in the frame those registers make, so the
config records them (``servos.JOINT.registers``) and the driver checks the servo still has them.
"""

from __future__ import annotations

from dataclasses import dataclass

from robopose.errors import ModelError

POSITION = 3
EXTENDED_POSITION = 4
CURRENT_BASED_POSITION = 5
OPERATING_MODES = {POSITION: "position", EXTENDED_POSITION: "extended position",
                   CURRENT_BASED_POSITION: "current-based position"}
HOMING_OFFSET_RANGE = 1_044_479  # [ticks] the X series' Homing Offset takes ±this
EXTENDED_TICKS = 1_048_575  # [ticks] Goal Position takes ±this in modes 4 and 5


@dataclass(frozen=True)
class ServoRegisters:
    """What the servo's own calibration registers held when the config was calibrated.

    ``homing_offset`` [ticks] and ``reverse`` (Drive Mode bit 0) default to a servo with no
    calibration of its own; ``operating_mode`` is 3, 4 or 5, or ``None`` for "any position mode"
    (then positions are taken to stay within one turn).
    """

    homing_offset: int = 0
    reverse: bool = False
    operating_mode: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.homing_offset, int) or isinstance(self.homing_offset, bool) or \
                not -HOMING_OFFSET_RANGE <= self.homing_offset <= HOMING_OFFSET_RANGE:
            raise ModelError(f"homing_offset must be an integer within ±{HOMING_OFFSET_RANGE} "
                             f"ticks, got {self.homing_offset!r}")
        if not isinstance(self.reverse, bool):
            raise ModelError(f"reverse must be true or false, got {self.reverse!r}")
        if self.operating_mode is not None and self.operating_mode not in OPERATING_MODES:
            raise ModelError(f"operating_mode must be one of {sorted(OPERATING_MODES)} "
                             f"({', '.join(OPERATING_MODES.values())}), got {self.operating_mode!r}")

    @property
    def is_default(self) -> bool:
        """No calibration in the servo and no mode recorded: what a config without
        ``registers`` means."""
        return self == ServoRegisters()

    @property
    def frame(self) -> tuple[int, bool]:
        """The two registers that shape the position frame: (Homing Offset, reverse)."""
        return (self.homing_offset, self.reverse)

    @property
    def multi_turn(self) -> bool:
        """Whether positions may run past one turn (modes 4 and 5)."""
        return self.operating_mode in (EXTENDED_POSITION, CURRENT_BASED_POSITION)

    def as_recorded(self) -> ServoRegisters:
        """What a config records of these: nothing for a plain servo in position mode (the
        default means exactly that), else all three."""
        if self.frame == (0, False) and not self.multi_turn:
            return ServoRegisters()
        return self

    def describe(self) -> str:
        """``Homing Offset 1024, reverse, extended position mode (4)`` style text."""
        parts = [f"Homing Offset {self.homing_offset}", "reverse" if self.reverse else "normal"]
        if self.operating_mode is not None:
            parts.append(f"{OPERATING_MODES[self.operating_mode]} mode ({self.operating_mode})")
        return ", ".join(parts)
