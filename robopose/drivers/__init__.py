"""Drivers: an arm's servo map on dynamixel-sdk, streaming joint values safely.

The port string picks the transport (a device path, a pty, ``sim://NAME``, ``spy://...``);
nothing here knows which one is underneath. Layers, bottom up:

- :mod:`~robopose.drivers.port` — ``PortHandler`` over ``serial_for_url``; USB latency tuning.
- :mod:`~robopose.drivers.servo_bus` — :class:`ServoBus`, the bus interface the link needs.
- :mod:`~robopose.drivers.bus` — :class:`DynamixelBus` (a :class:`ServoBus`): typed errors,
  bounded retries, a lock; its group transactions are a component (``bus_groups``).
- :mod:`~robopose.drivers.registers`, :mod:`~robopose.drivers.units` — tables and conversions.
- :mod:`~robopose.drivers.link` — :class:`ArmLink`: connect check, limits, torque, teach.
- :mod:`~robopose.drivers.streamer` — :class:`Streamer`: one safe tick at a time.
- :mod:`~robopose.drivers.live_follower` — :class:`LiveFollower`: follow a wanted pose tick by
  tick (soft start, step rule, one stop); the editor's live mode and the player both use it.
- :mod:`~robopose.drivers.player` — :func:`play` / :func:`move_to`: soft start, paced playback,
  soft stop, statistics. :mod:`~robopose.drivers.pacing` — clocks and absolute deadlines.
- :mod:`~robopose.drivers.teach` — teach mode; :mod:`~robopose.drivers.recorder` — recording
  the measured motion; :mod:`~robopose.drivers.scan` — bus discovery.
"""

from robopose.drivers.bus import DynamixelBus, Ping, SyncResult
from robopose.drivers.link import ArmLink, ServoLink
from robopose.drivers.live_follower import (
    FollowOptions,
    LiveFollower,
    LiveFollowerFactory,
    open_live_follower,
)
from robopose.drivers.pacing import Clock, MonotonicClock, Pacer, TimingStats, raise_priority
from robopose.drivers.player import Phase, PlaybackReport, PlayOptions, Progress, move_to, play
from robopose.drivers.port import UrlPortHandler, enable_url_handlers, tune_latency
from robopose.drivers.recorder import RecordBuffer, Recording, RecordingEnd, record
from robopose.drivers.registers import AX_SERIES, X_SERIES, Register, RegisterTable, register_table
from robopose.drivers.safety import ClampCounts, CommandLimiter
from robopose.drivers.scan import FoundServo, scan
from robopose.drivers.servo_bus import ServoBus
from robopose.drivers.streamer import EndAction, Streamer, StreamOptions, StreamReport, StreamState
from robopose.drivers.teach import capture_pose, release
from robopose.drivers.units import TickMap, joint_to_ticks, ticks_to_joint

__all__ = [
    "AX_SERIES",
    "X_SERIES",
    "ArmLink",
    "ClampCounts",
    "Clock",
    "CommandLimiter",
    "DynamixelBus",
    "EndAction",
    "FollowOptions",
    "FoundServo",
    "LiveFollower",
    "LiveFollowerFactory",
    "MonotonicClock",
    "Pacer",
    "Phase",
    "Ping",
    "PlayOptions",
    "PlaybackReport",
    "Progress",
    "RecordBuffer",
    "Recording",
    "RecordingEnd",
    "Register",
    "RegisterTable",
    "ServoBus",
    "ServoLink",
    "StreamOptions",
    "StreamReport",
    "StreamState",
    "Streamer",
    "SyncResult",
    "TickMap",
    "TimingStats",
    "UrlPortHandler",
    "capture_pose",
    "enable_url_handlers",
    "joint_to_ticks",
    "move_to",
    "open_live_follower",
    "play",
    "raise_priority",
    "record",
    "register_table",
    "release",
    "scan",
    "ticks_to_joint",
    "tune_latency",
]
