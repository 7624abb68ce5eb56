"""A simulated Dynamixel bus that dynamixel-sdk (or any serial client) can talk to, byte for byte.

API summary::

    import serial, robopose.sim as sim

    bus = sim.SimBus.from_arm(arm)                  # one SimServo per ServoSpec, bus baud/protocol
    bus = sim.SimBus.from_config("configs/openmanipulator_x.yaml", positions={11: 1000},
                                 goals={11: 3000})  # raw Present / stale Goal Position [ticks]
    bus = sim.SimBus([sim.SimServo("XL430-W250", 1, baudrate=1_000_000)])

    with sim.registered("arm", bus) as url:         # url == "sim://arm"
        port = serial.serial_for_url(url, baudrate=1_000_000, timeout=0)
    serial.serial_for_url("sim://omx?config=configs/openmanipulator_x.yaml")  # built on the fly
    sim.lookup("omx")                               # the same SimBus object

    bus.step(0.1); bus.advance_to(2.0)              # virtual time [s]; motion happens here
    bus[11].get("Present Position"); bus[11].set("Goal Position", 2048)   # no checks
    bus.stats.wire_time                             # [s] summed wire time of all transactions
    bus.listeners.append(print)                     # called with every Transaction
    bus.faults.drop = 0.1; bus.faults.corrupt = 0.05   # seeded: Faults(seed=...)
    bus.mute(12, at=1.5); bus.unmute(12)
    bus.raise_hardware_error(13, "overload")        # Alert bit, torque off, until reboot

    sim.PtyServer(bus, realtime=True).start()        # .path is /dev/pts/N (see pty_server)

Modules: codec2/codec1 (framing), tables/table_data (control tables), servo/checks/physics/
motion/publish (one servo), dispatch2/dispatch1 (instructions), bus (timing, faults), faults,
clock, registry, protocol_sim (pyserial ``sim://``), pty_server, describe (transaction log).
docs/sim.md has the details. This package never imports robopose.drivers.
"""

from __future__ import annotations

import serial

from robopose.sim.bus import SimBus, Transaction, wire_time
from robopose.sim.clock import BusTime, RealClock, VirtualClock
from robopose.sim.faults import Faults
from robopose.sim.registry import lookup, register, registered, unregister
from robopose.sim.servo import SimServo
from robopose.sim.status import ALERT, HardwareError, Result

if "robopose.sim" not in serial.protocol_handler_packages:
    serial.protocol_handler_packages.append("robopose.sim")

__all__ = [
    "ALERT",
    "BusTime",
    "Faults",
    "HardwareError",
    "RealClock",
    "Result",
    "SimBus",
    "SimServo",
    "Transaction",
    "VirtualClock",
    "lookup",
    "register",
    "registered",
    "unregister",
    "wire_time",
]
