"""No colliding goal reaches a servo: play() and move_to() refuse a run that collides before
anything is sent, and a guarded stream holds at the last collision-free pose."""

from __future__ import annotations

import numpy as np
import pytest

from robopose.collision import CollisionChecker
from robopose.drivers import PlayOptions, Streamer, StreamOptions, move_to, play
from robopose.motion import Animation, Loop, Timeline
from robopose.motion.collision_check import check_collisions

RATE = 100.0


def _goal_poses(sim_bus, link):
    """Every pose the servos were told to take: one per transaction that wrote Goal Position
    (a Sync Write carries all servos), the servos not in it at their previous goal."""
    reg = link.table.goal_position
    current = {i: sim_bus[i].get("Present Position") for i in link.ids}  # torque on writes these
    poses: list[np.ndarray] = []

    def record(tr) -> None:
        req = tr.request
        servo_id, inst, params = req[4], req[7], req[8:-2]  # Protocol 2.0
        start = int.from_bytes(params[:2], "little")
        changed = False
        if inst in (0x03, 0x04) and start <= reg.address and (
                reg.address + reg.size <= start + len(params) - 2):
            data = params[2:][reg.address - start:reg.address - start + reg.size]
            current[servo_id], changed = int.from_bytes(data, "little", signed=True), True
        elif inst == 0x83 and start <= reg.address and (
                reg.address + reg.size <= start + int.from_bytes(params[2:4], "little")):
            length = int.from_bytes(params[2:4], "little")
            body = params[4:]
            for k in range(0, len(body) - length + 1, length + 1):
                chunk = body[k + 1:k + 1 + length]
                current[body[k]] = int.from_bytes(chunk[reg.address - start:reg.address - start
                                                        + reg.size], "little", signed=True)
                changed = True
        if changed:
            ticks = np.array([current[i] for i in link.ids], dtype=np.int64)
            poses.append(link.pose_from(link.ticks.to_joint(ticks)).q)

    sim_bus.listeners.append(record)
    return poses


def _animation(arm, poses, loop=None):
    timeline = Timeline(arm.tree)
    for t, pose in poses:
        timeline = timeline.add_pose(t, pose)
    return Animation("arm.yaml", timeline, loop or Loop.once())


def _through_the_table(arm):
    home = arm.named_pose("home")
    return _animation(arm, [(0.0, home), (2.0, home.replace(joint2=1.2, joint3=0.3))])


def _through_itself(arm):
    home = arm.named_pose("home")
    return _animation(arm, [(0.0, home), (2.0, home.replace(joint3=1.4, joint4=1.97))])


@pytest.mark.parametrize("motion, pair", [(_through_the_table, "floor"),
                                          (_through_itself, "joint4")])
def test_play_refuses_a_colliding_animation_and_sends_nothing(omx, connect, motion, pair):
    link, sim_bus, clock = connect(omx)
    goals = _goal_poses(sim_bus, link)
    report = play(Streamer(link, StreamOptions(rate_hz=RATE), clock), motion(omx))
    assert report.refused and not report.ok and report.stream.ticks == 0
    assert report.collision.startswith("animation: ") and pair in report.collision
    assert " at " in report.collision and "overlap by" in report.collision  # time and depth
    assert "nothing moved" in report.format()
    assert goals == [] and all(sim_bus[i].get("Torque Enable") == 0 for i in link.ids)


def _seam_animation(arm, loop):
    """A and B are clear and so is A → home → B, but the straight way back from B to A is not."""
    home = arm.named_pose("home")
    a = home.replace(joint1=0.0, joint2=0.37, joint3=0.32, joint4=1.97, gripper=0.0)
    b = home.replace(joint1=0.0, joint2=1.2, joint3=-1.46, joint4=-0.59, gripper=0.0)
    return _animation(arm, [(0.0, a), (1.5, home), (3.0, b)], loop)


def _standing_at(arm, pose):
    """``positions=`` for the simulated bus: every servo standing at ``pose``."""
    from robopose.drivers.units import joint_to_ticks

    return {s.id: joint_to_ticks(pose[s.joint], s, s.servo_model) for s in arm.servos}


def test_a_loop_whose_seam_collides_is_refused(omx, connect):
    once = _seam_animation(omx, Loop.once())
    assert check_collisions(omx, once, RATE).ok  # one pass alone is clear
    link, sim_bus, clock = connect(omx, positions=_standing_at(omx, once.first_pose))
    goals = _goal_poses(sim_bus, link)
    report = play(Streamer(link, StreamOptions(rate_hz=RATE), clock), once,
                  PlayOptions(loop=Loop.infinite()))
    assert report.refused and report.collision.startswith("loop seam") and goals == []
    assert "floor" in report.collision
    report = play(Streamer(link, StreamOptions(rate_hz=RATE), clock), once,
                  PlayOptions(soft_stop=False))
    assert report.ok and not report.refused and len(goals) > 0


def test_a_soft_start_through_the_table_is_refused(omx, connect):
    # The arm stands straight up; the way to the first frame sweeps the gripper through the
    # table though both ends are clear.
    link, sim_bus, clock = connect(omx)
    checker = CollisionChecker(omx.tree, omx.collision)
    animation = _seam_animation(omx, Loop.once())
    assert checker.clearance(link.read_pose()) > 0 and checker.clearance(animation.first_pose) > 0
    goals = _goal_poses(sim_bus, link)
    report = play(Streamer(link, StreamOptions(rate_hz=RATE), clock), animation)
    assert report.refused and report.collision.startswith("soft start") and goals == []


def test_move_to_a_pose_in_the_table_is_refused(omx, connect):
    link, sim_bus, clock = connect(omx)
    goals = _goal_poses(sim_bus, link)
    report = move_to(Streamer(link, StreamOptions(rate_hz=RATE), clock),
                     omx.named_pose("home").replace(joint2=1.2, joint3=0.3))
    assert report.refused and report.collision.startswith("move: ") and "floor" in report.collision
    assert goals == []


@pytest.mark.parametrize("motion", [_through_the_table, _through_itself])
def test_a_guarded_stream_never_sends_a_colliding_goal_and_holds_saying_why(omx, connect, motion):
    link, sim_bus, clock = connect(omx)
    checker = CollisionChecker(omx.tree, omx.collision)
    goals = _goal_poses(sim_bus, link)
    animation = motion(omx)
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    streamer.start(base=animation.first_pose)
    ticks = int(animation.duration * RATE * 3)  # long enough to reach the first frame first
    for k in range(ticks):
        clock.sleep_until(clock.now() + 1.0 / RATE)
        t = max(0.0, k / RATE - animation.duration)  # a second of the first frame, then the motion
        streamer.command(animation.sample(min(t, animation.duration)))
    stop = streamer.collision_stop
    assert stop is not None and "holding at the last collision-free pose" in stop.describe()
    assert streamer.report().collision_stops >= 1
    assert len(goals) > ticks // 2
    clearances = checker.clearance(np.array(goals))
    assert clearances.min() > 0.0, clearances.min()
    assert np.allclose(goals[-1], goals[-10])  # it holds there, streaming that pose
    # The wanted pose collides all the way in: it never followed again.
    streamer.stop()


def test_a_held_stream_follows_again_once_the_wanted_pose_is_clear(omx, connect):
    link, _, clock = connect(omx)
    home = omx.named_pose("home")
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    streamer.start(base=home)
    for target, n in ((home, 300), (home.replace(joint2=1.2, joint3=0.3), 300)):
        for _ in range(n):
            clock.sleep_until(clock.now() + 1.0 / RATE)
            streamer.command(target)
    assert streamer.collision_stop is not None
    held = streamer.commanded()
    for _ in range(400):
        clock.sleep_until(clock.now() + 1.0 / RATE)
        streamer.command(home)
    assert streamer.collision_stop is None
    assert streamer.commanded().q == pytest.approx(home.q, abs=1e-3)
    assert not np.allclose(held.q, home.q, atol=1e-3)
    streamer.stop()


def _koch_poses_in_contact(koch, count, seed=7):
    """Random in-limit Koch poses at least 10 mm into the arm itself or the table."""
    checker = CollisionChecker(koch.tree, koch.collision)
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        q = rng.uniform(koch.tree.lower, koch.tree.upper)
        if checker.clearance(q) < -0.01:
            found.append(koch.tree.zero_pose().replace(dict(zip(koch.tree.names, q))))
    return found


def test_a_move_out_of_contact_arrives_or_is_refused_before_anything_moves(koch, connect):
    # An arm switched on in contact (resting on the table, folded into itself) may leave it,
    # never deeper than it stands: each move either gets home or is refused up front, naming
    # the way deeper; none stops half way, none waits for ever.
    home = koch.named_pose("home")
    checker = CollisionChecker(koch.tree, koch.collision)
    outcomes = {"arrived": 0, "refused": 0}
    for start in _koch_poses_in_contact(koch, 8):
        link, sim_bus, clock = connect(koch, joint_values=start.as_dict())
        goals = _goal_poses(sim_bus, link)
        report = move_to(Streamer(link, StreamOptions(rate_hz=RATE), clock), home)
        assert report.fault is None, report.format()
        if report.refused:
            assert "stands in contact" in report.collision and "deeper first" in report.collision
            assert goals == []
            outcomes["refused"] += 1
            continue
        assert link.read_pose().q == pytest.approx(home.clip(koch.tree).q, abs=2e-3)
        clearances = checker.clearance(np.array(goals))
        # Never deeper than where torque came on (the measured pose, in whole ticks).
        assert clearances.min() >= clearances[0] - 1e-9
        outcomes["arrived"] += 1
    assert outcomes["arrived"] and outcomes["refused"], outcomes


def test_a_player_held_short_of_a_collision_gives_up_and_holds(omx, connect):
    # The guard holds a target it cannot reach without a contact; a run (unlike the editor's
    # live mode) does not wait for ever: after give_up_after it ends with the arm held there.
    from robopose.drivers import LiveFollower
    from robopose.errors import CollisionHeld

    link, sim_bus, clock = connect(omx)
    streamer = Streamer(link, StreamOptions(rate_hz=RATE), clock)
    follower = LiveFollower.around(streamer, give_up_after=1.5)
    home = omx.named_pose("home")
    follower.start(home)
    for _ in range(300):
        clock.sleep_until(clock.now() + 1.0 / RATE)
        follower.tick()
    follower.target(home.replace(joint2=1.2, joint3=0.3))  # in the table
    held_ticks = 0
    with pytest.raises(CollisionHeld) as raised:
        for _ in range(2000):
            clock.sleep_until(clock.now() + 1.0 / RATE)
            follower.tick()
            held_ticks += streamer.collision_stop is not None
    assert "floor" in str(raised.value) and "1.5 s" in str(raised.value)
    assert held_ticks == pytest.approx(1.5 * RATE, abs=2)
    held = streamer.commanded()
    assert CollisionChecker(omx.tree, omx.collision).clearance(held) > 0
    follower.stop()
    assert link.read_pose().q == pytest.approx(held.q, abs=2e-3)  # torque on where it held
    assert all(sim_bus[i].get("Torque Enable") == 1 for i in link.ids)
