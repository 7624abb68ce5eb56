"""Recording by hand on the simulated bus: servos turned through the sim's API while the
recorder reads them; the reduced animation gives the motion back within the tolerance."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from robopose.drivers import MonotonicClock, release
from robopose.drivers.recorder import RecordBuffer, RecordingEnd, record
from robopose.drivers.units import joint_to_ticks
from robopose.errors import ModelError
from robopose.motion import Animation
from robopose.motion.key_reduction import joint_tolerances, reduce_keys
from tests.cli.port_loss_support import forwarded


def motion(t: float) -> dict[str, float]:
    """Where the hand has the two released joints at ``t`` [s]: a sweep, a pause, a wave."""
    if t < 1.0:
        joint2 = -0.6 * (3 * t**2 - 2 * t**3)
    elif t < 1.5:
        joint2 = -0.6
    else:
        joint2 = -0.6 + 0.3 * math.sin(2.0 * (t - 1.5))
    return {"joint2": joint2, "joint4": 0.5 * math.sin(1.3 * t)}


class Hand:
    """The bus's virtual time, turning the released servos along :func:`motion` at each tick
    (its time counted from the first tick)."""

    def __init__(self, arm, sim_bus, clock) -> None:
        self.arm, self.sim_bus, self.clock = arm, sim_bus, clock
        self.origin: float | None = None

    def now(self) -> float:
        return self.clock.now()

    def sleep_until(self, t: float) -> None:
        self.clock.sleep_until(t)
        self.origin = t if self.origin is None else self.origin
        for joint, q in motion(t - self.origin).items():
            spec = self.arm.servo(joint)
            self.sim_bus[spec.id].turn_by_hand(joint_to_ticks(q, spec, spec.servo_model))


def test_a_motion_turned_by_hand_comes_back_within_the_tolerance(omx, connect):
    link, sim_bus, clock = connect(omx)
    start = {s.joint: sim_bus[s.id].get("Present Position") for s in link.servos}
    release(link, ["joint2", "joint4"])
    recording = record(link, Hand(omx, sim_bus, clock), rate_hz=100.0, duration=4.0)

    assert recording.end is RecordingEnd.DURATION
    assert recording.samples == 401 and recording.duration == pytest.approx(4.0)
    assert recording.joints == ("joint1", "joint2", "joint3", "joint4", "gripper")
    reduction = reduce_keys(omx.tree, recording.joints, recording.times, recording.values,
                            math.radians(0.5))
    animation = Animation("arm.yaml", reduction.timeline)
    assert animation.duration == pytest.approx(4.0)
    played = animation.timeline.sample_many(recording.times)
    tree = omx.tree
    tick = max(joint_to_ticks(1.0, omx.servo(j), omx.servo(j).servo_model) -
               joint_to_ticks(0.0, omx.servo(j), omx.servo(j).servo_model) for j in ("joint2",))
    half_tick = 0.5 / tick  # [rad] the servo reports whole ticks
    for joint in ("joint2", "joint4"):
        truth = np.array([motion(t)[joint] for t in recording.times])
        error = np.abs(played[:, tree.index(joint)] - truth)
        assert error.max() <= math.radians(0.5) + half_tick + 1e-9, joint
    # The held joints did not move, kept their torque and need no more than their two ends.
    for joint in ("joint1", "joint3"):
        spec = omx.servo(joint)
        assert sim_bus[spec.id].get("Torque Enable") == 1
        assert sim_bus[spec.id].get("Present Position") == start[joint]
        assert reduction.keys[recording.joints.index(joint)] == 2
    assert reduction.keys[recording.joints.index("joint2")] < 40


def test_a_stop_ends_the_recording_and_keeps_every_sample(omx, connect):
    link, _, clock = connect(omx)
    stop = threading.Event()

    def seen(t, values):
        if t >= 0.5:
            stop.set()

    recording = record(link, clock, rate_hz=50.0, stop=stop, on_sample=seen)
    assert recording.end is RecordingEnd.STOPPED
    assert recording.samples == 26 and recording.times[-1] == pytest.approx(0.5)
    assert np.all(np.diff(recording.times) == pytest.approx(0.02))


def test_ctrl_c_ends_the_recording_normally(omx, connect):
    link, _, clock = connect(omx)

    def seen(t, values):
        if t >= 0.2:
            raise KeyboardInterrupt

    recording = record(link, clock, rate_hz=100.0, on_sample=seen)
    assert recording.end is RecordingEnd.INTERRUPTED
    assert recording.samples == 21 and recording.values.shape == (21, 5)


def test_a_lost_port_ends_the_recording_keeping_what_was_read(omx):
    from robopose.drivers import ArmLink, DynamixelBus

    url, script = forwarded(omx)
    link = ArmLink(omx, DynamixelBus(url, omx.bus.baudrate, omx.bus.protocol,
                                     latency_timer_ms=0.5)).connect()
    seen_times: list[float] = []
    try:
        def seen(t, values):
            seen_times.append(t)
            if len(seen_times) == 11:  # the cable pulled after the 11th sample
                script.fail = OSError(5, "Input/output error")

        recording = record(link, MonotonicClock(), rate_hz=100.0, duration=5.0, on_sample=seen)
    finally:
        link.close()
    assert recording.end is RecordingEnd.PORT_LOST
    assert recording.lost is not None and url in str(recording.lost)
    assert recording.samples == 11
    assert recording.times.tolist() == pytest.approx(seen_times)


def test_values_past_a_limit_are_kept_at_the_limit(omx, connect):
    link, sim_bus, clock = connect(omx)
    release(link, ["joint2"])
    spec = omx.servo("joint2")
    sim_bus[spec.id].turn_by_hand(joint_to_ticks(1.9, spec, spec.servo_model))  # limit 1.5
    recording = record(link, clock, rate_hz=100.0, duration=0.05)
    assert recording.values[:, 1] == pytest.approx(1.5)


def test_the_buffer_drops_a_sample_not_later_than_the_last(omx):
    buffer = RecordBuffer(("joint1", "joint2"))
    assert buffer.add(10.0, np.array([0.1, 0.2]))
    assert not buffer.add(10.0, np.array([0.3, 0.4]))
    assert buffer.add(10.01, np.array([0.3, 0.4]))
    recording = buffer.recording()
    assert recording.times.tolist() == [0.0, 0.01]
    with pytest.raises(ModelError, match="2 joints"):
        buffer.add(11.0, np.array([0.1]))
    assert joint_tolerances(omx.tree, ("joint1", "gripper")).tolist() == [math.radians(0.5), 0.0005]
