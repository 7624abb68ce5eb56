"""Recording by hand: the measured motion of the arm, read at the bus rate.

:func:`record` reads Present Position of every servo (one group read a tick) at absolute
deadlines (:class:`~robopose.drivers.pacing.Pacer`) while the arm is moved by hand (teach
mode: :func:`~robopose.drivers.teach.release`) or by anything else, until a duration passes,
a stop is asked for, Ctrl+C, or the port goes. It only reads: the torque of every servo stays
as it was, so held joints keep holding. Whatever ended it, the samples read so far are kept.
:class:`RecordBuffer` is the same accumulation for a loop that reads the arm itself (the
editor's hardware panel records the pose it measures each frame).

Reduce a :class:`Recording` to key frames with :func:`robopose.motion.key_reduction.reduce_keys`.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum

import numpy as np

from robopose.drivers.link import ArmLink
from robopose.drivers.pacing import Clock, Pacer
from robopose.errors import BusError, ModelError, PortLost

DEFAULT_RECORD_RATE_HZ = 100.0
TIME_DIGITS = 6  # sample times are kept to the microsecond [s]


class RecordingEnd(Enum):
    """Why a recording ended."""

    DURATION = "duration"  # the asked duration passed
    STOPPED = "stopped"  # a stop was asked for (Enter, the editor's Record toggle)
    INTERRUPTED = "interrupted"  # Ctrl+C
    PORT_LOST = "port lost"  # the port went away; the samples before it are kept


@dataclass(frozen=True, eq=False)
class Recording:
    """Measured joint values: ``times`` (T,) [s] from the first sample, ``values`` (T, J)
    [rad or m] of ``joints``; why it ended, the port loss if that ended it, and how many
    ticks read nothing (a servo silent past its retries: that tick has no sample)."""

    joints: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray
    end: RecordingEnd = RecordingEnd.STOPPED
    lost: PortLost | None = None
    missed: int = 0

    @property
    def samples(self) -> int:
        return len(self.times)

    @property
    def duration(self) -> float:
        """From the first sample to the last [s]."""
        return float(self.times[-1]) if len(self.times) else 0.0


class RecordBuffer:
    """Samples of ``joints`` appended one at a time (each time later than the last)."""

    def __init__(self, joints: Sequence[str]) -> None:
        self.joints = tuple(joints)
        self._times: list[float] = []
        self._rows: list[np.ndarray] = []
        self._start: float | None = None

    def __len__(self) -> int:
        return len(self._times)

    @property
    def duration(self) -> float:
        """From the first sample to the last [s]."""
        return self._times[-1] if self._times else 0.0

    def add(self, t: float, values: Sequence[float] | np.ndarray) -> bool:
        """Append the values [rad or m] of the joints measured at ``t`` [s, any origin];
        a time not later than the last sample's is dropped (returns False)."""
        if self._start is None:
            self._start = t
        local = round(t - self._start, TIME_DIGITS)
        if self._times and not local > self._times[-1]:
            return False
        row = np.asarray(values, dtype=float)
        if row.shape != (len(self.joints),):
            raise ModelError(f"a sample of {len(self.joints)} joints, got shape {row.shape}")
        self._times.append(local)
        self._rows.append(row.copy())
        return True

    def recording(self, end: RecordingEnd = RecordingEnd.STOPPED, lost: PortLost | None = None,
                  missed: int = 0) -> Recording:
        times = np.array(self._times, dtype=float)
        values = (np.vstack(self._rows) if self._rows
                  else np.zeros((0, len(self.joints))))
        return Recording(self.joints, times, values, end, lost, missed)


def recorded_joints(link: ArmLink) -> tuple[str, ...]:
    """The joints a recording keeps: every servoed joint that can be keyed (followers are
    set from their leaders, so their servos are read but not kept)."""
    independent = set(link.arm.tree.independent)
    return tuple(s.joint for s in link.servos if s.joint in independent)


def record(link: ArmLink, clock: Clock, *, rate_hz: float = DEFAULT_RECORD_RATE_HZ,
           duration: float | None = None, stop: threading.Event | None = None,
           on_sample: Callable[[float, np.ndarray], None] | None = None) -> Recording:
    """Read the arm every ``1/rate_hz`` s [Hz] on ``clock`` until ``duration`` [s] (None: no
    end), ``stop`` is set, Ctrl+C, or the port is lost; returns what was read.

    The first sample is at once; the last at ``duration`` when that ended it. Each sample's
    time is its tick's deadline (what the pacer woke for), so a late wake-up does not shift it.
    ``on_sample(t, values)`` sees every sample as it comes (a progress line). Values are
    clipped into the joint limits, as a captured pose is. Nothing is written to the servos.
    """
    if duration is not None and not duration >= 0.0:
        raise ModelError(f"a recording lasts zero seconds or more, got {duration!r}")
    joints = recorded_joints(link)
    columns = [i for i, s in enumerate(link.servos) if s.joint in set(joints)]
    lower, upper = link.lower()[columns], link.upper()[columns]
    buffer = RecordBuffer(joints)
    pacer = Pacer(clock, rate_hz)
    start = pacer.start()
    end = RecordingEnd.STOPPED
    lost: PortLost | None = None
    missed = 0
    try:
        while True:
            if stop is not None and stop.is_set():
                break
            deadline = pacer.wait()
            elapsed = deadline - start
            if duration is not None and elapsed > duration + 0.5 * pacer.period:
                end = RecordingEnd.DURATION
                break
            try:
                values = np.clip(link.read_present()[columns], lower, upper)
            except PortLost as exc:
                end, lost = RecordingEnd.PORT_LOST, exc
                break
            except BusError:
                if link.lost is not None:
                    end, lost = RecordingEnd.PORT_LOST, link.lost
                    break
                missed += 1  # a silent servo: this tick has no sample
                continue
            buffer.add(elapsed, values)
            if on_sample is not None:
                on_sample(elapsed, values)
            if duration is not None and elapsed >= duration - 0.5 * pacer.period:
                end = RecordingEnd.DURATION
                break
    except KeyboardInterrupt:
        end = RecordingEnd.INTERRUPTED
    return buffer.recording(end, lost, missed)
