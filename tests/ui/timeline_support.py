"""Shared pieces of the timeline and hardware tests: the bundled OpenMANIPULATOR-X."""

import functools
import itertools
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OMX_FILE = ROOT / "configs" / "openmanipulator_x.yaml"


@lru_cache(maxsize=1)
def omx_arm():
    from robopose.config import load_arm

    return load_arm(OMX_FILE)



class SimPorts:
    """A port resolver for the hardware session: ``sim://`` becomes a fresh simulated bus
    for the arm, in virtual time, resting at its ``rest`` pose."""

    def __init__(self, arm, **joint_values) -> None:
        self.arm = arm
        self.joint_values = joint_values  # where the servos start, if not at rest
        self.buses = []

    def __call__(self, port):
        import robopose.sim as sim
        from robopose.ui.hardware.ports import PortLease

        if port != "sim://":
            return PortLease(port)
        rest = self.arm.named_pose("rest").clip(self.arm.tree).as_dict() | self.joint_values
        bus = sim.SimBus.from_arm(self.arm, joint_values=rest, clock=sim.VirtualClock())
        name = f"ui-test-{id(self)}-{next(_counter)}"
        url = sim.register(name, bus)
        self.buses.append(bus)
        return PortLease(url, 0.5, lambda: sim.unregister(name))

    @property
    def bus(self):
        return self.buses[-1]

    @property
    def clock(self):
        """A driver clock on the latest bus's virtual time (what a live stream measures its
        steps by), for the driver (see :func:`connector`)."""
        return _LatestBusTime(self)


def connector(ports, clock="bus", resolve=None):
    """The hardware session's connector over ``ports``, as the command line builds it, with
    the driver on the latest simulated bus's virtual time (``clock=None``: the wall clock)."""
    from robopose.drivers import open_live_follower
    from robopose.ui.hardware.ports import follow_ports

    driver_clock = ports.clock if clock == "bus" else clock
    return follow_ports(functools.partial(open_live_follower, clock=driver_clock),
                        resolve or ports)


class _LatestBusTime:
    def __init__(self, ports) -> None:
        self.ports = ports

    def now(self) -> float:
        return self.ports.bus.time if self.ports.buses else 0.0

    def sleep_until(self, t: float) -> None:
        self.ports.bus.advance_to(t)


_counter = itertools.count()
