"""What a streaming session reads back each tick, and the faults it finds there.

:class:`ReadBack` keeps the measured positions of a :class:`~robopose.drivers.streamer.Streamer`
(Present Position [ticks] and joint values [rad or m], link order), how many ticks each servo has
been silent, the missed replies and the worst tracking error. After each goal
(:meth:`ReadBack.after_goal`) it reads every servo in one (Fast) Sync Read and stops the arm —
through the ``hold`` it is given, before raising — when a servo stays silent past the budget
(:class:`~robopose.errors.ServoSilent`), raises its Alert bit
(:class:`~robopose.errors.HardwareFault`), stops following or moves faster than its cap, or its
Bus Watchdog tripped (:class:`~robopose.errors.MotionFault`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from robopose.drivers.link import ArmLink
from robopose.drivers.motion_watch import MotionWatch
from robopose.drivers.registers import CURRENT_POSITION_MODE, interpret_status
from robopose.drivers.servo_caps import ServoCaps, speed_caps
from robopose.drivers.stream_reads import hardware_fault, tripped_watchdog, watchdog_tripped_on
from robopose.drivers.stream_types import StreamOptions
from robopose.errors import MotionFault, ServoSilent

__all__ = ["ReadBack"]


class ReadBack:
    """The measured side of a stream on ``link`` (see the module docstring); ``hold`` stops the
    arm where it is and marks the stream faulted."""

    def __init__(self, link: ArmLink, options: StreamOptions, hold: Callable[[], None]) -> None:
        self.link = link
        self.options = options
        self.hold = hold
        n = len(link.servos)
        self.present = np.zeros(n)
        self.present_ticks = np.zeros(n, dtype=np.int64)
        self.silent = np.zeros(n, dtype=np.int64)
        self.worst = np.zeros(n)
        self.missed = 0
        self.fast = False  # Fast Sync Read in use
        self.watch: MotionWatch | None = None

    def fresh(self) -> np.ndarray:
        """Present Position of every servo now [rad or m]; raises ServoSilent naming a silent one."""
        self.present_ticks = self.link.read_present_ticks(self.options.retries + 1)
        self.present = self.link.to_joint(self.present_ticks)
        self.silent[:] = 0
        return self.present

    def held(self, present_ticks: np.ndarray) -> None:
        """The positions [ticks] read for a hold are the latest reading."""
        self.present_ticks = present_ticks
        self.present = self.link.to_joint(present_ticks)

    def begin_watch(self, caps: ServoCaps) -> None:
        """Watch the measured motion from now on (when the options ask for it)."""
        if not self.options.check_motion:
            return
        if self.watch is None:
            link, options = self.link, self.options
            self.watch = MotionWatch(link.velocity_caps(), speed_caps(link, caps),
                                     link.joint_per_tick, options.rate_hz, options.motion_window_s,
                                     np.array([s.operating_mode == CURRENT_POSITION_MODE
                                               for s in link.servos]))
        self.watch.reset()

    def reset_watch(self) -> None:
        """The goals were not the caller's (a lead-in): the motion window starts again."""
        if self.watch is not None:
            self.watch.reset()

    def after_goal(self, previous_goal: np.ndarray, goal: np.ndarray, began: float,
                   now: Callable[[], float]) -> None:
        """Read the arm back after ``goal`` went out (``previous_goal`` the one before, both
        [rad or m]) at ``began`` [s]; ``now()`` is the driver clock. Holds and raises on a fault."""
        link, options = self.link, self.options
        ids = link.ids
        result = link.read_positions(fast=self.fast, retries=options.retries)
        values, errors = result.values, result.errors
        ticks = np.fromiter((values.get(i, 0) for i in ids), np.int64, len(ids))
        if not result.missing:  # the common case, kept cheap
            answered = np.ones(len(ids), dtype=bool)
            self.present_ticks = ticks
            self.present = link.to_joint(ticks)
            self.silent[:] = 0
        else:
            answered = np.array([i in values for i in ids])
            if answered.any():
                self.present_ticks = np.where(answered, ticks, self.present_ticks)
                self.present = np.where(answered, link.to_joint(ticks), self.present)
            self.missed += int(np.count_nonzero(~answered))
            self.silent = np.where(answered, 0, self.silent + 1)
        np.maximum(self.worst, np.abs(self.present - previous_goal), out=self.worst)
        if any(errors.values()):
            for k, servo_id in enumerate(ids):
                error = errors.get(servo_id, 0)
                if error and interpret_status(link.protocol, error).alert:
                    self.hold()
                    raise hardware_fault(link, k, error)
        if result.missing:
            over = np.flatnonzero(self.silent >= options.silence_ticks)
            if over.size:
                k = int(over[0])
                servo = link.servos[k]
                self.hold()
                raise ServoSilent(servo.id, servo.joint, "Present Position",
                                  int(self.silent[k]) * (1 + options.retries))
        if self.watch is not None:
            found = self.watch.observe(began, self.present, goal, answered, now())
            if found is not None:
                self.fault_motion(found.index, found.kind, found.detail)

    def check_watchdog(self) -> None:
        """Hold and raise :class:`MotionFault` when a servo's Bus Watchdog reads tripped."""
        k = tripped_watchdog(self.link)
        if k is not None:
            self.fault_motion(k, "watchdog", "Bus Watchdog tripped (reads -1) while streaming: "
                              "the servo stopped and refuses its goals")

    def fault_motion(self, k: int, kind: str, detail: str) -> None:
        """Stop the arm and raise :class:`MotionFault` for servo ``k``; a servo that stopped
        following is asked why (a tripped watchdog refuses goals)."""
        servo = self.link.servos[k]
        # Asked before the hold, whose disarm would clear the evidence.
        if kind == "not following" and watchdog_tripped_on(self.link, k):
            kind, detail = "watchdog", (detail + "; its Bus Watchdog had tripped (reads -1), so "
                                        "the servo refused them")
        self.hold()
        raise MotionFault(servo.id, servo.joint, kind, detail)
