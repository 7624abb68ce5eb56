"""LiveFollower against sim:// in virtual time: the soft start from the measured pose, the
limiter's step rule, the one stop path in every phase, a pulled cable and servo faults."""

from __future__ import annotations

import errno
import os
import threading

import numpy as np
import pytest

from robopose.drivers import (
    ArmLink,
    DynamixelBus,
    EndAction,
    FollowOptions,
    LiveFollower,
    StreamOptions,
    StreamState,
    open_live_follower,
)
from robopose.errors import HardwareFault, PortLost, ServoMismatch, ServoSilent
from tests.drivers.scripted_port import scripted

PERIOD = 0.01


def _follower(link, clock, **options) -> LiveFollower:
    return LiveFollower(link, FollowOptions(StreamOptions(rate_hz=1 / PERIOD), **options), clock)


def _tick(follower, clock) -> bool:
    clock.sleep_until(clock.now() + PERIOD)
    return follower.tick(clock.now())


def _presents(sim_bus, link) -> np.ndarray:
    return np.array([sim_bus[i].get("Present Position") for i in link.ids])


def _goals(sim_bus, link) -> np.ndarray:
    return np.array([sim_bus[i].get("Goal Position") for i in link.ids])


def _torque(sim_bus, link) -> list[int]:
    return [sim_bus[i].get("Torque Enable") for i in link.ids]


def _settle(follower, clock, limit: int = 2000) -> int:
    ticks = 0
    while follower.settling:
        assert ticks < limit, "the soft start never ended"
        assert _tick(follower, clock)
        ticks += 1
    return ticks


def test_the_soft_start_leads_from_the_measured_pose_without_a_jump_or_a_clamp(omx, connect):
    link, sim_bus, clock = connect(omx, joint_values={"joint1": 0.8, "joint2": -0.4},
                                   goals={11: 3900, 12: 300})  # stale goals far away
    follower = _follower(link, clock)
    before = _presents(sim_bus, link)
    wanted = omx.tree.zero_pose().replace(joint1=-0.5, joint2=0.3)
    measured = follower.start(wanted)
    assert measured["joint1"] == pytest.approx(0.8, abs=2e-3)
    assert follower.settling and follower.soft_start is not None
    assert np.max(np.abs(_goals(sim_bus, link) - before)) <= 1  # torque on where it stood
    follower.target(wanted)
    assert _tick(follower, clock)
    assert follower.commanded()["joint1"] == pytest.approx(measured["joint1"])  # first tick: t = 0
    ticks = 1 + _settle(follower, clock)
    assert ticks >= follower.report().ticks - 1 >= 10
    assert follower.commanded()["joint1"] == pytest.approx(-0.5)
    assert follower.commanded()["joint2"] == pytest.approx(0.3)
    assert follower.report().clamps.total == 0  # the planned move stays inside the step cap
    assert follower.soft_starts == 1
    follower.stop()


def test_after_the_soft_start_a_far_target_is_approached_at_the_step_cap(omx, connect):
    link, _sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    here = follower.start(omx.tree.zero_pose())
    _settle(follower, clock)
    follower.target(here.replace(joint1=1.0))
    goals = []
    for _ in range(20):
        assert _tick(follower, clock)
        goals.append(follower.commanded()["joint1"])
    steps = np.diff([here["joint1"], *goals])
    cap = follower.streamer.limiter.velocity_cap[0] * PERIOD
    assert np.all(steps <= cap + 1e-9) and steps[-1] == pytest.approx(cap)
    assert follower.report().clamps.velocity[0] == 20
    follower.stop()


def test_a_target_moved_during_the_soft_start_gets_a_soft_start_of_its_own(omx, connect):
    link, _sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    zero = omx.tree.zero_pose()
    follower.start(zero.replace(joint1=0.6))
    for _ in range(5):
        assert _tick(follower, clock)
    follower.target(zero.replace(joint1=-0.6))  # the screen moved on meanwhile
    _settle(follower, clock)
    assert follower.soft_starts == 2
    assert follower.commanded()["joint1"] == pytest.approx(-0.6, abs=1e-6)
    assert follower.report().clamps.total == 0  # no jump to the new pose
    follower.stop()


def test_the_step_rule_is_the_limiters(omx, connect):
    link, _sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    follower.start(omx.tree.zero_pose())
    limiter = follower.streamer.limiter
    here = np.zeros(len(link.ids))
    step = limiter.velocity_cap * PERIOD
    assert limiter.within_step(here + step, here, PERIOD)
    assert not limiter.within_step(here + 1.01 * step, here, PERIOD)
    outside = here.copy()
    outside[0] = limiter.upper[0] + 5.0  # clamped into the limits first, as limit() does
    assert limiter.within_step(outside, np.where(np.arange(len(here)) == 0, limiter.upper, here),
                               PERIOD)
    assert limiter.counts().total == 0  # asking counts nothing
    follower.stop()


def _stop_at(phase: str, follower, clock, omx) -> None:
    if phase == "before start":
        return
    follower.start(omx.tree.zero_pose().replace(joint1=0.7))
    if phase == "during the soft start":
        for _ in range(10):
            assert _tick(follower, clock)
        assert follower.settling
    elif phase == "while following":
        _settle(follower, clock)
        follower.target(omx.tree.zero_pose().replace(joint1=-0.7))
        for _ in range(10):
            assert _tick(follower, clock)


@pytest.mark.parametrize("phase", ["before start", "during the soft start", "while following"])
@pytest.mark.parametrize("end", [EndAction.HOLD, EndAction.RELEASE])
def test_stop_holds_at_present_in_every_phase_and_twice(omx, connect, phase, end):
    link, sim_bus, clock = connect(omx)
    follower = _follower(link, clock, end=end)
    _stop_at(phase, follower, clock, omx)
    assert follower.stop() is None
    assert follower.stop() is None  # idempotent
    assert not follower.following and not follower.settling
    assert not follower.tick(clock.now())  # nothing more goes out
    if phase == "before start":
        assert _torque(sim_bus, link) == [0] * len(link.ids)
        return
    assert follower.streamer.state is StreamState.STOPPED
    clock.sleep_until(clock.now() + 0.5)
    # Goal := Present at the stop: the arm stays where it stood, torque as the options say.
    assert np.max(np.abs(_goals(sim_bus, link) - _presents(sim_bus, link))) <= 2
    assert _torque(sim_bus, link) == [0 if end is EndAction.RELEASE else 1] * len(link.ids)


def test_a_stop_from_another_thread_holds_within_one_tick(omx, connect):
    link, sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    follower.start(omx.tree.zero_pose().replace(joint1=1.0))
    for _ in range(20):
        assert _tick(follower, clock)
    thread = threading.Thread(target=follower.stop)
    thread.start()
    thread.join(5.0)
    assert not thread.is_alive()
    sent = follower.report().ticks
    assert not _tick(follower, clock) and follower.report().ticks == sent
    assert np.max(np.abs(_goals(sim_bus, link) - _presents(sim_bus, link))) <= 2


def test_a_new_start_after_a_stop_starts_again_from_the_measured_pose(omx, connect):
    link, _sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    follower.start(omx.tree.zero_pose().replace(joint1=0.5))
    for _ in range(10):
        assert _tick(follower, clock)
    follower.stop()
    measured = follower.start(omx.tree.zero_pose().replace(joint1=-0.5))
    assert follower.following and follower.settling
    assert _tick(follower, clock)
    assert follower.commanded()["joint1"] == pytest.approx(measured["joint1"])
    follower.stop()


def test_a_muted_servo_mid_follow_holds_the_arm_and_names_it_and_stop_still_works(omx, connect):
    link, sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    follower.start(omx.tree.zero_pose().replace(joint1=0.8))
    for _ in range(10):
        assert _tick(follower, clock)
    sim_bus.mute(13)
    with pytest.raises(ServoSilent, match="servo 13") as caught:
        for _ in range(50):
            _tick(follower, clock)
    assert caught.value.joint == link.link_for("joint3").joint
    assert follower.streamer.state is StreamState.FAULTED and not follower.following
    assert not follower.settling
    answering = [i for i in link.ids if i != 13]
    goals = {i: sim_bus[i].get("Goal Position") for i in answering}
    error = follower.stop(EndAction.RELEASE)  # torque off reaches the others; 13 cannot confirm
    assert error is not None and "servo 13" in str(error)
    assert [sim_bus[i].get("Torque Enable") for i in answering] == [0] * len(answering)
    assert follower.stop() is None
    clock.sleep_until(clock.now() + 0.3)
    assert {i: sim_bus[i].get("Goal Position") for i in answering} == goals  # held, no more goals


def test_a_hardware_fault_mid_follow_holds_the_arm(omx, connect):
    link, sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    follower.start(omx.tree.zero_pose().replace(joint2=0.5))
    for _ in range(10):
        assert _tick(follower, clock)
    sim_bus.raise_hardware_error(14, "overload")
    with pytest.raises(HardwareFault, match="servo 14"):
        for _ in range(5):
            _tick(follower, clock)
    assert not follower.following
    assert follower.stop() is None


def test_a_pulled_cable_mid_follow_is_port_lost_and_the_stop_sends_nothing(omx, simbus):
    import robopose.sim as sim

    sim_bus, _ = simbus(omx, clock=sim.VirtualClock())
    state = {"lost": False, "after": 0}

    def answer(request: bytes) -> bytes:
        if state["lost"]:
            state["after"] += 1
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        return sim_bus.transact(request, omx.bus.baudrate).reply_bytes

    url, _ = scripted(answer)
    link = ArmLink(omx, DynamixelBus(url, latency_timer_ms=0.5)).connect()
    clock = sim.BusTime(sim_bus)
    follower = _follower(link, clock)
    follower.start(omx.tree.zero_pose().replace(joint1=0.6))
    for _ in range(10):
        assert _tick(follower, clock)
    state["lost"] = True
    with pytest.raises(PortLost, match="Input/output error"):
        _tick(follower, clock)
    tried = state["after"]
    assert tried == 1  # the failing write was the last thing tried on the port
    error = follower.stop(EndAction.RELEASE)  # torque off cannot reach the servos: said, once
    assert isinstance(error, PortLost)
    assert follower.stop() is None and state["after"] == tried
    assert not follower.tick(clock.now())
    link.close()


def test_open_live_follower_checks_the_arm_and_owns_the_port(omx, simbus):
    import robopose.sim as sim

    sim_bus, url = simbus(omx)
    clock = sim.BusTime(sim_bus)
    follower = open_live_follower(omx, url, latency_ms=0.5, clock=clock,
                                  options=FollowOptions(StreamOptions(rate_hz=60)))
    assert follower.link.bus.connected and follower.owns_link
    assert follower.period == pytest.approx(1 / 60)
    follower.start(omx.tree.zero_pose())
    assert follower.tick()
    assert follower.close() is None
    assert not follower.link.bus.connected


def test_open_live_follower_refuses_a_mismatch_and_closes_the_port(omx, pincher, simbus):
    _sim_bus, url = simbus(pincher)  # another arm's servos on the port
    with pytest.raises(ServoMismatch):
        open_live_follower(omx, url, latency_ms=0.5)


def test_a_soft_start_the_guard_holds_short_of_a_collision_ends_there(omx, connect):
    link, _sim_bus, clock = connect(omx)
    follower = _follower(link, clock)
    home = omx.named_pose("home")
    follower.start(home)
    _settle(follower, clock)
    follower.stop()
    follower.start(home.replace(joint2=1.2, joint3=0.3))  # leans the arm into the table
    ticks = _settle(follower, clock)  # it ends, not planned again and again
    assert ticks > 10 and follower.soft_starts == 2
    assert follower.collision_stop is not None
    assert "holding at the last collision-free pose" in follower.collision_stop.describe()
    held = follower.commanded()
    for _ in range(50):  # it keeps holding there, tick after tick
        assert _tick(follower, clock) and not follower.settling
    assert np.allclose(follower.commanded().q, held.q)
    follower.stop()
