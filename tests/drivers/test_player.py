"""play() and move_to() on sim:// in virtual time: the invariants over generated animations,
soft start and stop, Ctrl-C, faults and statistics."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robopose.drivers import EndAction, Phase, PlayOptions, Streamer, StreamOptions, move_to, play
from robopose.errors import HardwareFault, ServoSilent
from robopose.motion import Animation, Interpolation, Keyframe, Loop, PartialPose, Timeline

RATE = 100.0


# These runs test limits, caps and stops with motions drawn at random or through the table;
# the collision refusal of such motions is tested in test_player_collisions.py.
ANY_PATH = {"avoid_collisions": False}

def _animation(arm, keys, loop=1):
    tree = arm.tree
    # Mimic joints are never keyed: their leaders carry them.
    frames = [Keyframe(t, PartialPose(tree, {n: v for n, v in zip(tree.names, q)
                                              if n not in tree.followers}), interp)
              for t, q, interp in keys]
    return Animation("arm.yaml", Timeline(tree, frames), Loop(count=loop))


@st.composite
def animations(draw, tree):
    n = draw(st.integers(1, 4))
    t = 0.0
    keys = []
    lower, upper = np.asarray(tree.lower), np.asarray(tree.upper)
    span = upper - lower
    for _ in range(n):
        fractions = draw(st.lists(st.floats(-0.3, 1.3), min_size=len(tree), max_size=len(tree)))
        q = lower + span * np.array(fractions)  # up to 30 % of the range past either limit
        interp = draw(st.sampled_from(list(Interpolation)))
        keys.append((t, q, interp))
        t += draw(st.floats(0.05, 0.3))
    return keys


class Recorder:
    """Goal Position of every servo after each tick, read from the simulated servos."""

    def __init__(self, sim_bus, link) -> None:
        self.sim_bus, self.link = sim_bus, link
        self.goals = [[sim_bus[i].get("Goal Position") for i in link.ids]]
        self.presents = [[sim_bus[i].get("Present Position") for i in link.ids]]
        self.phases = []

    def __call__(self, progress) -> None:
        self.goals.append([self.sim_bus[i].get("Goal Position") for i in self.link.ids])
        self.presents.append([self.sim_bus[i].get("Present Position") for i in self.link.ids])
        self.phases.append(progress.phase)


def _check_invariants(arm, connect, data):
    tree = arm.tree
    start = {n: data.draw(st.floats(float(lo), float(hi)), label=n)
             for n, lo, hi in zip(tree.names, tree.lower, tree.upper)}
    top = max(s.servo_model.max_tick for s in arm.servos)
    ids = [s.id for s in arm.servos][::2]
    stale = {i: data.draw(st.integers(0, top), label=f"goal {i}") for i in ids}
    link, sim_bus, clock = connect(arm, joint_values=start, goals=stale)
    animation = _animation(arm, data.draw(animations(tree)))
    rec = Recorder(sim_bus, link)
    report = play(Streamer(link, StreamOptions(rate_hz=RATE, **ANY_PATH), clock), animation,
                  PlayOptions(transition_speed=1.0), on_progress=rec)
    assert report.ok, report.fault
    goals = np.array(rec.goals, dtype=float)
    low = np.array([s.tick_low for s in link.servos])
    high = np.array([s.tick_high for s in link.servos])
    assert np.all(goals[1:] >= low) and np.all(goals[1:] <= high)
    # Step cap in ticks: cap [unit/s] / rate, one tick of rounding on either side.
    cap_ticks = link.velocity_caps() / RATE / link.ticks.joint_per_tick
    steps = np.abs(np.diff(goals[1:], axis=0))
    assert np.all(steps <= cap_ticks + 1.0)
    # Torque on with a stale goal: the first goal sent is where the servo stood.
    presents = np.array(rec.presents, dtype=float)
    assert np.all(np.abs(goals[1] - presents[0]) <= cap_ticks + 1.0)
    assert report.timing.ticks == len(rec.phases)


@settings(max_examples=12, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_generated_animations_never_leave_limits_or_exceed_the_caps(omx, connect, data):
    _check_invariants(omx, connect, data)


@settings(max_examples=5, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_the_invariants_hold_on_protocol_1_too(pincher, connect, data):
    _check_invariants(pincher, connect, data)


def test_play_runs_soft_start_animation_and_soft_stop_to_rest(omx, connect):
    link, sim_bus, clock = connect(omx)
    first = {"joint1": 0.3, "joint2": -0.5, "joint3": 0.4, "joint4": 0.2, "gripper": 0.01}
    last = {"joint1": -0.3, "joint2": -0.6, "joint3": 0.5, "joint4": 0.1, "gripper": 0.0}
    tree = omx.tree
    animation = _animation(omx, [(0.0, [first.get(n, 0.0) for n in tree.names], "smooth"),
                                 (1.0, [last.get(n, 0.0) for n in tree.names], "smooth"),
                                 (2.0, [first.get(n, 0.0) for n in tree.names], "smooth")], loop=2)
    rec = Recorder(sim_bus, link)
    report = play(Streamer(link, StreamOptions(), clock), animation, on_progress=rec)
    assert report.ok and not report.interrupted
    names = [p for p, _ in report.phases]
    assert names == [Phase.SOFT_START, Phase.ANIMATION, Phase.SOFT_STOP]
    assert dict(report.phases)[Phase.ANIMATION] == pytest.approx(4.0, abs=0.02)
    rest = omx.named_pose("rest")
    final = link.read_pose()
    assert np.allclose(final.q, rest.q, atol=0.01)
    assert report.timing.achieved_hz == pytest.approx(100.0, rel=0.01)
    assert report.stream.retries == 0 and report.stream.clamps.total == 0
    assert "tracking  worst" in report.format() and " rad (" in report.format()


def test_a_loop_seam_jump_is_clamped_and_counted(omx, connect):
    link, _, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "smooth"), (1.0, [0.3, 0, 0, 0, 0], "smooth")],
                           loop=2)
    report = play(Streamer(link, StreamOptions(), clock), animation, PlayOptions(soft_stop=False))
    clamps = report.stream.clamps
    # Jumping 0.3 rad back at 2 rad/s takes at most 15 ticks at 100 Hz (fewer: the target
    # rises again meanwhile).
    assert 0 < clamps.velocity[0] <= 15 and sum(clamps.velocity[1:]) == 0
    assert f"joint1 (limit 0, speed {clamps.velocity[0]})" in clamps.format()


def test_ctrl_c_stops_softly_at_the_rest_pose(omx, connect):
    link, sim_bus, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "smooth"),
                                 (2.0, [0.5, -0.5, 0.5, 0.5, 0.01], "smooth")])
    ticks = {"n": 0}

    def interrupt(progress):
        if progress.phase is Phase.ANIMATION:
            ticks["n"] += 1
            if ticks["n"] == 50:
                raise KeyboardInterrupt

    report = play(Streamer(link, StreamOptions(), clock), animation, on_progress=interrupt)
    assert report.interrupted and report.ok
    assert [p for p, _ in report.phases][-1] is Phase.SOFT_STOP
    assert dict(report.phases)[Phase.ANIMATION] == pytest.approx(0.5, abs=0.02)
    assert np.allclose(link.read_pose().q, omx.named_pose("rest").q, atol=0.01)
    assert all(sim_bus[i].get("Torque Enable") == 1 for i in link.ids)


def test_a_second_ctrl_c_holds_where_the_arm_is(omx, connect):
    link, _sim_bus, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "smooth"), (2.0, [0.5] * 4 + [0.01], "smooth")])
    seen = {"anim": 0, "stop": 0}

    def interrupt(progress):
        key = {Phase.ANIMATION: "anim", Phase.SOFT_STOP: "stop"}.get(progress.phase)
        if key:
            seen[key] += 1
            if seen[key] == 10:
                raise KeyboardInterrupt

    report = play(Streamer(link, StreamOptions(**ANY_PATH), clock), animation, on_progress=interrupt)
    assert report.interrupted
    assert dict(report.phases)[Phase.SOFT_STOP] == pytest.approx(0.1, abs=0.02)
    assert not np.allclose(link.read_pose().q, omx.named_pose("rest").q, atol=0.05)


def test_a_fault_mid_animation_ends_the_run_with_the_error(omx, connect):
    link, sim_bus, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "smooth"), (2.0, [0.5] * 4 + [0.01], "smooth")])

    def fault(progress):
        if progress.phase is Phase.ANIMATION and progress.time >= 0.5:
            sim_bus.raise_hardware_error(14, "overheating")

    report = play(Streamer(link, StreamOptions(**ANY_PATH), clock), animation, on_progress=fault)
    assert isinstance(report.fault, HardwareFault)
    assert report.fault.joint == "joint4" and report.fault.flags == ("overheating",)
    assert "FAULT     servo 14" in report.format()
    assert dict(report.phases)[Phase.ANIMATION] == pytest.approx(0.51, abs=0.02)
    assert Phase.SOFT_STOP not in dict(report.phases)


def test_a_muted_servo_ends_the_run_naming_it(omx, connect):
    link, sim_bus, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "linear"), (1.0, [0.3] * 4 + [0.0], "linear")])
    sim_bus.mute(15, at=sim_bus.time + 0.5)
    report = play(Streamer(link, StreamOptions(**ANY_PATH), clock), animation)
    assert isinstance(report.fault, ServoSilent) and report.fault.joint == "gripper"


def test_move_to_a_named_pose_and_release(omx, connect):
    link, sim_bus, clock = connect(omx)
    home = omx.named_pose("home")
    report = move_to(Streamer(link, StreamOptions(), clock), home, PlayOptions(end=EndAction.RELEASE))
    assert report.ok and report.stream.clamps.total == 0
    assert np.allclose(link.read_pose().q, home.q, atol=0.01)
    assert all(sim_bus[i].get("Torque Enable") == 0 for i in link.ids)


def test_speed_and_loop_options(omx, connect):
    link, _, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "smooth"), (1.0, [0.2] * 4 + [0.0], "smooth")])
    report = play(Streamer(link, StreamOptions(), clock), animation,
                  PlayOptions(speed=2.0, loop=Loop(count=3), soft_stop=False))
    assert dict(report.phases)[Phase.ANIMATION] == pytest.approx(1.5, abs=0.02)
    with pytest.raises(ValueError, match="speed"):
        PlayOptions(speed=0.0)


def test_an_emergency_stop_from_another_thread_halts_the_run(omx, connect):
    import threading

    link, sim_bus, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "linear"), (2.0, [0.8] * 4 + [0.01], "linear")])
    streamer = Streamer(link, StreamOptions(**ANY_PATH), clock)

    def stop_midway(progress):
        if progress.phase is Phase.ANIMATION and progress.time >= 0.5:
            stopper = threading.Thread(target=streamer.stop)
            stopper.start()
            stopper.join()

    report = play(streamer, animation, on_progress=stop_midway)
    assert report.halted and report.ok and not report.interrupted
    assert Phase.SOFT_STOP not in dict(report.phases)
    held = [sim_bus[i].get("Present Position") for i in link.ids]
    sim_bus.step(1.0)
    moved = max(abs(sim_bus[i].get("Present Position") - h) for i, h in zip(link.ids, held))
    assert moved <= 0.8 / 2.0 * 0.01 / link.servos[0].model.rad_per_tick + 2
    assert "emergency stop" in report.format()


def _full_speed(arm):
    """joint1 and the gripper at their velocity caps (2 rad/s, 0.02 m/s) for 1.4 s."""
    tree = arm.tree
    zero = [0.0] * len(tree)
    start, end = list(zero), list(zero)
    start[0], end[0] = -1.4, 1.4
    start[4], end[4] = -0.009, 0.019
    return _animation(arm, [(0.0, start, "linear"), (1.4, end, "linear")])


class Commanded:
    """The streamer's commanded goal [rad or m] and the servos' Goal Position [ticks] after each
    tick; raises KeyboardInterrupt on the ``at``-th tick of each phase in ``interrupts``."""

    def __init__(self, streamer, sim_bus, interrupts) -> None:
        self.streamer, self.sim_bus = streamer, sim_bus
        self.interrupts = dict(interrupts)
        self.counts = {}
        self.goals, self.ticks, self.phases = [], [], []

    def __call__(self, progress) -> None:
        link = self.streamer.link
        self.goals.append(self.streamer.commanded().q[link.indices])
        self.ticks.append([self.sim_bus[i].get("Goal Position") for i in link.ids])
        self.phases.append(progress.phase)
        n = self.counts[progress.phase] = self.counts.get(progress.phase, 0) + 1
        if self.interrupts.get(progress.phase) == n:
            raise KeyboardInterrupt


def test_a_soft_stop_from_full_speed_never_steps_over_the_acceleration_cap(omx, connect):
    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    rec = Commanded(streamer, sim_bus, {Phase.ANIMATION: 70})
    report = play(streamer, _full_speed(omx), on_progress=rec)
    assert report.interrupted and not report.held and report.ok
    assert report.stream.clamps.total == 0 and "blended to the exit pose" in report.format()
    assert [p for p, _ in report.phases] == [Phase.SOFT_START, Phase.ANIMATION, Phase.BRAKE,
                                            Phase.SOFT_STOP]
    # 2 rad/s at 8 rad/s² takes 0.25 s to stop; the gripper (0.02 at 0.2) needs 0.1 s.
    assert dict(report.phases)[Phase.BRAKE] == pytest.approx(0.24, abs=1e-9)
    last = rec.phases.index(Phase.BRAKE) - 1
    assert rec.phases[last] is Phase.ANIMATION
    goals = np.array(rec.goals)[last - 1:]  # from the last animation step to the rest pose
    step = np.diff(goals, axis=0)
    assert step[0] == pytest.approx([2.0 / RATE, 0, 0, 0, 0.02 / RATE], abs=1e-9)  # full speed
    caps = np.array([s.spec.max_acceleration for s in link.servos])
    assert np.all(np.abs(np.diff(step, axis=0)) <= caps / RATE**2 * (1 + 1e-9))
    # The same on the wire, within a tick of rounding either way.
    wire = np.diff(np.array(rec.ticks, dtype=float)[last - 1:], n=2, axis=0)
    assert np.all(np.abs(wire) <= caps / RATE**2 / link.ticks.joint_per_tick + 2.0)
    assert np.allclose(link.read_pose().q, omx.named_pose("rest").q, atol=0.01)


def test_a_second_ctrl_c_while_braking_holds_within_one_tick(omx, connect):
    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    rec = Commanded(streamer, sim_bus, {Phase.ANIMATION: 70, Phase.BRAKE: 5})
    report = play(streamer, _full_speed(omx), on_progress=rec)
    assert report.interrupted and report.held and report.ok
    assert [p for p, _ in report.phases][-1] is Phase.BRAKE
    assert dict(report.phases)[Phase.BRAKE] == pytest.approx(0.05, abs=0.011)
    held = [sim_bus[i].get("Present Position") for i in link.ids]
    assert [sim_bus[i].get("Goal Position") for i in link.ids] == held  # Goal := Present
    sim_bus.step(1.0)
    assert [sim_bus[i].get("Present Position") for i in link.ids] == pytest.approx(held, abs=1)


def _goals(sim_bus, link):
    return [sim_bus[i].get("Goal Position") for i in link.ids]


def test_a_stop_requested_before_play_refuses_to_move(omx, connect):
    link, sim_bus, clock = connect(omx, goals={11: 3000})
    streamer = Streamer(link, StreamOptions(), clock)
    streamer.request_stop()
    report = play(streamer, _full_speed(omx))
    assert report.refused and report.halted and not report.interrupted and report.ok
    assert report.phases == () and report.stream.ticks == 0 and report.timing.ticks == 0
    assert _goals(sim_bus, link)[0] == 3000
    assert all(sim_bus[i].get("Torque Enable") == 0 for i in link.ids)
    assert "nothing moved" in report.format() and "emergency" not in report.format()


def test_an_emergency_stop_before_play_on_a_started_stream_is_kept(omx, connect):
    import threading

    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(), clock)
    streamer.start()
    held = _goals(sim_bus, link)
    stopper = threading.Thread(target=streamer.stop)
    stopper.start()
    stopper.join()
    report = play(streamer, _full_speed(omx))
    assert report.refused and report.stream.ticks == 0
    sim_bus.step(1.0)
    assert _goals(sim_bus, link) == held
    assert report.format().count("stopped") == 1


def test_move_to_refuses_after_a_stop_request(omx, connect):
    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(), clock)
    before = _goals(sim_bus, link)
    streamer.request_stop()
    report = move_to(streamer, omx.named_pose("home"))
    assert report.refused and report.phases == () and _goals(sim_bus, link) == before


def test_ctrl_c_during_a_move_brakes_to_rest_within_the_caps(omx, connect):
    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    goal = omx.named_pose("rest").replace(joint1=1.5)
    rec = Commanded(streamer, sim_bus, {Phase.MOVE: 60})
    report = move_to(streamer, goal, PlayOptions(transition_speed=1.0), on_progress=rec)
    assert report.interrupted and not report.held and report.ok
    assert [p for p, _ in report.phases] == [Phase.MOVE, Phase.BRAKE]
    assert "interrupted: braked to rest" in report.format()
    step = np.diff(np.array(rec.goals)[rec.phases.index(Phase.BRAKE) - 2:], axis=0)
    caps = np.array([s.spec.max_acceleration for s in link.servos])
    assert np.abs(step[0, 0]) > 10 * caps[0] / RATE**2  # it was moving fast
    assert np.all(np.abs(np.diff(step, axis=0)) <= caps / RATE**2 * (1 + 1e-9))
    stopped = link.read_pose()["joint1"]
    assert 0.0 < stopped < 1.5 - 0.01
    sim_bus.step(1.0)
    assert link.read_pose()["joint1"] == pytest.approx(stopped, abs=0.005)  # at rest there


def test_a_second_ctrl_c_during_a_move_holds_at_once(omx, connect):
    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    rec = Commanded(streamer, sim_bus, {Phase.MOVE: 60, Phase.BRAKE: 3})
    report = move_to(streamer, omx.named_pose("rest").replace(joint1=1.5),
                     PlayOptions(transition_speed=1.0), on_progress=rec)
    assert report.interrupted and report.held
    assert "held where it was on a second stop request" in report.format()
    assert [sim_bus[i].get("Goal Position") for i in link.ids] == [
        sim_bus[i].get("Present Position") for i in link.ids]


def _start_outside_the_limits_in_force(arm, connect, goal_writes, data):
    """Narrowed limit registers on every other servo, a start anywhere the registers allow (also
    past the tree's limits), stale goals: every Goal Position the host ever asks for — accepted
    by the servo or not — is inside the registers and within a capped step of the last."""
    tree = arm.tree
    registers, start = {}, {}
    for k, spec in enumerate(arm.servos):
        m = spec.servo_model
        quarter = (m.max_tick - m.min_tick) // 4
        low, high = (m.min_tick + quarter, m.max_tick - quarter) if k % 2 else (m.min_tick, m.max_tick)
        registers[spec.id] = (low, high)
        start[spec.id] = data.draw(st.integers(low, high), label=f"start {spec.id}")
    stale = {s.id: data.draw(st.integers(*registers[s.id]), label=f"goal {s.id}") for s in arm.servos}
    link, sim_bus, clock = connect(arm, positions=start, goals=stale)
    names = ("CW Angle Limit", "CCW Angle Limit") if arm.bus.protocol == 1 else \
        ("Min Position Limit", "Max Position Limit")
    for servo_id, (low, high) in registers.items():
        sim_bus[servo_id].set(names[0], low)
        sim_bus[servo_id].set(names[1], high)
    link.close()
    link.connect()  # the limits are read at connect
    seen = goal_writes(sim_bus, link.table.goal_position.address, link.table.goal_position.size)
    animation = _animation(arm, data.draw(animations(tree)))
    stop_at = data.draw(st.one_of(st.none(), st.integers(1, 300)), label="Ctrl-C at tick")
    streamer = Streamer(link, StreamOptions(rate_hz=RATE, **ANY_PATH), clock)
    ticks = [0]

    def progress(_):
        ticks[0] += 1
        if ticks[0] == stop_at:
            streamer.request_stop()

    report = play(streamer, animation, PlayOptions(transition_speed=1.0), on_progress=progress)
    assert report.ok or report.stopped, report.fault
    assert seen
    last = dict(start)
    caps = dict(zip(link.ids, link.velocity_caps() / RATE / link.ticks.joint_per_tick))
    for servo_id, goal in seen:
        low, high = registers[servo_id]
        assert low <= goal <= high, (servo_id, goal, registers[servo_id])
        assert abs(goal - last[servo_id]) <= caps[servo_id] + 1.0, (servo_id, goal, last[servo_id])
        last[servo_id] = goal


@settings(max_examples=10, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_no_goal_outside_the_registers_nor_a_jump_from_any_start(omx, connect, goal_writes, data):
    _start_outside_the_limits_in_force(omx, connect, goal_writes, data)


@settings(max_examples=5, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_no_goal_outside_the_registers_nor_a_jump_on_protocol_1(pincher, connect, goal_writes, data):
    _start_outside_the_limits_in_force(pincher, connect, goal_writes, data)


def test_a_servo_that_cannot_confirm_its_release_is_the_reports_fault(omx, connect):
    link, sim_bus, clock = connect(omx)
    tree = omx.tree
    animation = _animation(omx, [(0.0, [0.0] * len(tree), "linear"), (0.5, [0.2] * 4 + [0.0], "linear")])

    def mute_at_the_release(tr):  # the first Write of Torque Enable (64) = 0
        if tr.request[7] == 0x03 and tr.request[8] == 64 and tr.request[10] == 0:
            sim_bus.mute(14)

    sim_bus.listeners.append(mute_at_the_release)
    report = play(Streamer(link, StreamOptions(), clock), animation, PlayOptions(end=EndAction.RELEASE))
    assert not report.ok and "servo 14: writing Torque Enable" in str(report.fault)
    assert all(sim_bus[i].get("Torque Enable") == 0 for i in link.ids)
