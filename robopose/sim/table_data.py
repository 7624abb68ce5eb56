"""Hand-kept control-table facts from the ROBOTIS e-Manual (what the SDK's ``.model`` files lack).

For each Protocol 2.0 model: initial value, access, range and signedness per item name (the
addresses come from the SDK files), and where EEPROM ends. For the AX-12A: the layout too.
Units are the e-Manual's raw units (pulses, 0.229 rpm, 0.1 V, °C, 2 µs ...).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Spec:
    """What the e-Manual says about one item. ``low``/``high`` ``None`` = the size's full range."""

    initial: int = 0
    access: str = "RW"
    low: int | None = None
    high: int | None = None
    signed: bool = False
    choices: tuple[int, ...] = ()

    def access_enum(self, enum: Any) -> Any:
        return enum(self.access)


UNLISTED = Spec()  # items the SDK lists that the sim gives no behaviour (e.g. gains)


def _ro(initial: int = 0, signed: bool = False) -> Spec:
    return Spec(initial, "R", signed=signed)


@dataclass(frozen=True)
class ModelData:
    specs: dict[str, Spec]
    eeprom_end: int  # addresses below this are EEPROM
    layout: dict[str, tuple[int, int]] = field(default_factory=dict)  # name → (address, size)
    # indirect banks: (SDK name of the first address item, of the first data item, count)
    indirect: tuple[tuple[str, str, int], ...] = ()


def _x_series(
    number: int,
    *,
    firmware: int,
    temperature_limit: int,
    voltage: tuple[int, int, int, int],  # max limit, min limit, lowest, highest [0.1 V]
    velocity_limit: tuple[int, int],  # initial, highest [0.229 rpm]
    current_limit: int | None,  # [model unit]; None: the model has no current sensing
    shutdown: int,
    gains: tuple[int, int, int, int, int],  # velocity I, P; position D, I, P
    modes: tuple[int, ...],
    baud_codes: int,
    indirect: tuple[tuple[str, str, int], ...],
) -> ModelData:
    vmax, vmin, vlow, vhigh = voltage
    vel_init, vel_high = velocity_limit
    specs: dict[str, Spec] = {
        "Model Number": _ro(number),
        "Model Information": _ro(),
        "Firmware Version": _ro(firmware),
        "ID": Spec(1, low=0, high=252),
        "Baud Rate": Spec(1, low=0, high=baud_codes - 1),
        "Return Delay Time": Spec(250, low=0, high=254),
        "Drive Mode": Spec(0, low=0, high=13),
        "Operating Mode": Spec(3, choices=modes),
        "Secondary(Shadow) ID": Spec(255, low=0, high=255),
        "Protocol Type": Spec(2, choices=(1, 2)),
        "Homing Offset": Spec(0, low=-1_044_479, high=1_044_479, signed=True),
        "Moving Threshold": Spec(10, low=0, high=1023),
        "Temperature Limit": Spec(temperature_limit, low=0, high=100),
        "Max Voltage Limit": Spec(vmax, low=vlow, high=vhigh),
        "Min Voltage Limit": Spec(vmin, low=vlow, high=vhigh),
        "PWM Limit": Spec(885, low=0, high=885),
        "Velocity Limit": Spec(vel_init, low=0, high=vel_high),
        "Max Position Limit": Spec(4095, low=0, high=4095),
        "Min Position Limit": Spec(0, low=0, high=4095),
        "PWM Slope": Spec(140, low=1, high=255),
        "Shutdown": Spec(shutdown, low=0, high=255),
        "Torque Enable": Spec(0, low=0, high=1),
        "LED": Spec(0, low=0, high=1),
        "Status Return Level": Spec(2, low=0, high=2),
        "Registered Instruction": _ro(),
        "Hardware Error Status": _ro(),
        "Velocity I Gain": Spec(gains[0], low=0, high=16383),
        "Velocity P Gain": Spec(gains[1], low=0, high=16383),
        "Position D Gain": Spec(gains[2], low=0, high=16383),
        "Position I Gain": Spec(gains[3], low=0, high=16383),
        "Position P Gain": Spec(gains[4], low=0, high=16383),
        "Feedforward 2nd Gain": Spec(0, low=0, high=16383),
        "Feedforward 1st Gain": Spec(0, low=0, high=16383),
        "Bus Watchdog": Spec(0, low=0, high=127, signed=True),
        "Goal PWM": Spec(885, low=-885, high=885, signed=True),
        "Goal Velocity": Spec(0, low=-vel_high, high=vel_high, signed=True),
        "Profile Acceleration": Spec(0, low=0, high=32767),
        "Profile Velocity": Spec(0, low=0, high=32767),
        "Goal Position": Spec(0, low=-1_048_575, high=1_048_575, signed=True),
        "Realtime Tick": _ro(),
        "Moving": _ro(),
        "Moving Status": _ro(),
        "Present PWM": _ro(signed=True),
        "Present Load": _ro(signed=True),
        "Present Current": _ro(signed=True),
        "Present Velocity": _ro(signed=True),
        "Present Position": _ro(signed=True),
        "Velocity Trajectory": _ro(signed=True),
        "Position Trajectory": _ro(signed=True),
        "Present Input Voltage": _ro(),
        "Present Temperature": _ro(),
    }
    if current_limit is not None:
        specs["Current Limit"] = Spec(current_limit, low=0, high=current_limit)
        specs["Goal Current"] = Spec(
            current_limit, low=-current_limit, high=current_limit, signed=True
        )
    return ModelData(specs, eeprom_end=64, indirect=indirect)


# Shutdown bits (Hardware Error Status uses the same): 0 input voltage, 2 overheating,
# 3 motor encoder, 4 electrical shock, 5 overload.
# X430: Indirect Address/Data 1–28 and 29–56 (the SDK names the second bank "... Read");
# XL330: 1–20 in one bank (the SDK's "... Read" names fall inside it).
X430_INDIRECT = (("Indirect Address 1", "Indirect Data 1", 28),
                 ("Indirect Address Read", "Indirect Data Read", 28))
X330_INDIRECT = (("Indirect Address 1", "Indirect Data 1", 20),)

X_MODELS: dict[str, ModelData] = {
    "XL430-W250": _x_series(
        1060, firmware=46, temperature_limit=72, voltage=(140, 60, 60, 140),
        velocity_limit=(265, 1023), current_limit=None, shutdown=52,
        gains=(1000, 100, 4000, 0, 640), modes=(1, 3, 4, 16), baud_codes=8,
        indirect=X430_INDIRECT,
    ),
    "XM430-W350": _x_series(
        1020, firmware=46, temperature_limit=80, voltage=(160, 95, 95, 160),
        velocity_limit=(200, 1023), current_limit=1193, shutdown=52,
        gains=(1920, 100, 0, 0, 800), modes=(0, 1, 3, 4, 5, 16), baud_codes=8,
        indirect=X430_INDIRECT,
    ),
    "XL330-M288": _x_series(
        1200, firmware=54, temperature_limit=70, voltage=(70, 35, 31, 70),
        velocity_limit=(445, 2047), current_limit=1750, shutdown=53,
        gains=(1600, 180, 0, 0, 400), modes=(0, 1, 3, 4, 5, 16), baud_codes=7,
        indirect=X330_INDIRECT,
    ),
}

_AX_LAYOUT: dict[str, tuple[int, int]] = {
    "Model Number": (0, 2), "Firmware Version": (2, 1), "ID": (3, 1), "Baud Rate": (4, 1),
    "Return Delay Time": (5, 1), "CW Angle Limit": (6, 2), "CCW Angle Limit": (8, 2),
    "Temperature Limit": (11, 1), "Min Voltage Limit": (12, 1), "Max Voltage Limit": (13, 1),
    "Max Torque": (14, 2), "Status Return Level": (16, 1), "Alarm LED": (17, 1),
    "Shutdown": (18, 1), "Torque Enable": (24, 1), "LED": (25, 1),
    "CW Compliance Margin": (26, 1), "CCW Compliance Margin": (27, 1),
    "CW Compliance Slope": (28, 1), "CCW Compliance Slope": (29, 1), "Goal Position": (30, 2),
    "Moving Speed": (32, 2), "Torque Limit": (34, 2), "Present Position": (36, 2),
    "Present Speed": (38, 2), "Present Load": (40, 2), "Present Voltage": (42, 1),
    "Present Temperature": (43, 1), "Registered": (44, 1), "Moving": (46, 1), "Lock": (47, 1),
    "Punch": (48, 2),
}

_AX_SPECS: dict[str, Spec] = {
    "Model Number": _ro(12), "Firmware Version": _ro(24), "ID": Spec(1, low=0, high=253),
    "Baud Rate": Spec(1, low=0, high=254), "Return Delay Time": Spec(250, low=0, high=254),
    "CW Angle Limit": Spec(0, low=0, high=1023), "CCW Angle Limit": Spec(1023, low=0, high=1023),
    "Temperature Limit": Spec(70, low=10, high=99), "Min Voltage Limit": Spec(60, low=50, high=160),
    "Max Voltage Limit": Spec(140, low=50, high=160), "Max Torque": Spec(1023, low=0, high=1023),
    "Status Return Level": Spec(2, low=0, high=2), "Alarm LED": Spec(36, low=0, high=127),
    "Shutdown": Spec(36, low=0, high=127), "Torque Enable": Spec(0, low=0, high=1),
    "LED": Spec(0, low=0, high=1), "CW Compliance Margin": Spec(1), "CCW Compliance Margin": Spec(1),
    "CW Compliance Slope": Spec(32, low=1, high=254), "CCW Compliance Slope": Spec(32, low=1, high=254),
    "Goal Position": Spec(512, low=0, high=1023), "Moving Speed": Spec(0, low=0, high=2047),
    "Torque Limit": Spec(1023, low=0, high=1023), "Present Position": _ro(),
    "Present Speed": _ro(), "Present Load": _ro(), "Present Voltage": _ro(),
    "Present Temperature": _ro(), "Registered": _ro(), "Moving": _ro(),
    "Lock": Spec(0, low=0, high=1), "Punch": Spec(32, low=0, high=1023),
}

MODELS: dict[str, ModelData] = {
    **X_MODELS,
    "AX-12A": ModelData(_AX_SPECS, eeprom_end=24, layout=_AX_LAYOUT),
}
