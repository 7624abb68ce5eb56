"""A mimic gripper on the simulated bus: the follower's own servo is commanded its derived value.

The arm has a yaw and a pitch joint and two finger servos; ``finger_r`` mimics ``finger_l`` by
−1 + 0.1 rad. The driver takes complete poses (the motion layer fills followers in), so the
follower servo's Goal Position is checked against the value its leader gives it.
"""

from __future__ import annotations

import numpy as np
import pytest

from robopose.drivers import PlayOptions, Streamer, StreamOptions, move_to, play
from robopose.drivers.units import joint_to_ticks
from robopose.model import Arm, Joint, JointTree, Mimic, ServoSpec
from robopose.motion import Animation, Interpolation, Keyframe, PartialPose, Timeline

RATE = 100.0
Y = (0.0, 1.0, 0.0)


def gripper_arm() -> Arm:
    tree = JointTree([
        Joint("yaw", lower=-2.0, upper=2.0),
        Joint("pitch", "yaw", axis=Y, origin_xyz=(0, 0, 0.1), lower=-1.5, upper=1.5),
        Joint("finger_l", "pitch", origin_xyz=(0.2, 0.02, 0), lower=-0.3, upper=1.0),
        Joint("finger_r", "pitch", origin_xyz=(0.2, -0.02, 0), lower=-1.2, upper=0.5,
              mimic=Mimic("finger_l", -1.0, 0.1)),
    ])
    servos = tuple(ServoSpec(name, i + 1, "XL430-W250", max_velocity=3.0)
                   for i, name in enumerate(tree.names))
    return Arm("mimic gripper", tree, servos)


def ticks(arm: Arm, joint: str, value: float) -> int:
    spec = arm.servo(joint)
    assert spec is not None
    return joint_to_ticks(value, spec, spec.servo_model)


class Goals:
    """Goal Position of the finger servos after every tick, read from the simulated servos."""

    def __init__(self, sim_bus) -> None:
        self.sim_bus = sim_bus
        self.rows: list[tuple[int, int]] = []

    def __call__(self, progress) -> None:
        self.rows.append((self.sim_bus[3].get("Goal Position"), self.sim_bus[4].get("Goal Position")))


def _streamer(link, clock) -> Streamer:
    return Streamer(link, StreamOptions(rate_hz=RATE, avoid_collisions=False), clock)


def test_the_follower_servo_tracks_its_leader_through_an_animation(connect):
    arm = gripper_arm()
    tree = arm.tree
    link, sim_bus, clock = connect(arm, joint_values=tree.zero_pose().as_dict())
    keys = [Keyframe(0.0, PartialPose(tree, {"yaw": 0.0, "pitch": 0.0, "finger_l": 0.0})),
            Keyframe(1.0, PartialPose(tree, {"pitch": 0.4, "finger_l": 0.8}), Interpolation.LINEAR),
            Keyframe(2.0, PartialPose(tree, {"finger_l": 0.2}))]
    animation = Animation("arm.yaml", Timeline(tree, keys))
    goals = Goals(sim_bus)
    report = play(_streamer(link, clock), animation, PlayOptions(soft_stop=False), on_progress=goals)
    assert report.ok, report.fault
    rows = np.array(goals.rows)
    assert len(rows) > 100
    # every tick: the follower's goal is the derived value of the leader's goal, within the
    # rounding of the two tick conversions
    left_q = link.ticks.to_joint(np.column_stack([np.zeros((len(rows), 2)), rows]))[:, 2]
    right_q = link.ticks.to_joint(np.column_stack([np.zeros((len(rows), 2)), rows]))[:, 3]
    np.testing.assert_allclose(right_q, -left_q + 0.1, atol=1.5 * link.joint_per_tick[3])
    # and it ends where the last key's leader value puts it
    assert rows[-1, 1] == ticks(arm, "finger_r", -0.2 + 0.1)
    assert rows[-1, 0] == ticks(arm, "finger_l", 0.2)


def test_move_to_commands_the_follower_its_derived_value(connect):
    arm = gripper_arm()
    link, sim_bus, clock = connect(arm)  # the follower's servo starts off its derived 0.1 rad
    goal = arm.tree.pose(finger_l=0.6, pitch=-0.3)
    report = move_to(_streamer(link, clock), goal)
    assert report.ok, report.fault
    assert sim_bus[4].get("Goal Position") == ticks(arm, "finger_r", -0.5)
    assert sim_bus[3].get("Goal Position") == ticks(arm, "finger_l", 0.6)
    # the simulated servo gets there
    sim_bus.step(2.0)
    assert abs(sim_bus[4].get("Present Position") - ticks(arm, "finger_r", -0.5)) <= 2


def test_a_goal_given_through_the_follower_moves_both_servos(connect):
    arm = gripper_arm()
    link, sim_bus, clock = connect(arm)
    goal = arm.tree.move_joint(arm.tree.zero_pose(), "finger_r", -0.7)  # drags the follower
    assert goal["finger_l"] == pytest.approx(0.8)
    report = move_to(_streamer(link, clock), goal)
    assert report.ok, report.fault
    assert sim_bus[3].get("Goal Position") == ticks(arm, "finger_l", 0.8)
    assert sim_bus[4].get("Goal Position") == ticks(arm, "finger_r", -0.7)


def test_a_follower_without_a_servo_of_its_own_plays(connect):
    # as the OpenMANIPULATOR-X's gripper_sub: the tree has more joints than the bus has servos,
    # so what the player streams must be put into the link's order
    full = gripper_arm()
    arm = Arm(full.name, full.tree, tuple(s for s in full.servos if s.joint != "finger_r"))
    tree = arm.tree
    link, sim_bus, clock = connect(arm, joint_values=tree.zero_pose().as_dict())
    keys = [Keyframe(0.0, PartialPose(tree, {"pitch": 0.0, "finger_l": 0.0})),
            Keyframe(1.0, PartialPose(tree, {"pitch": 0.5, "finger_l": 0.7}))]
    report = play(_streamer(link, clock), Animation("arm.yaml", Timeline(tree, keys)),
                  PlayOptions(soft_stop=False))
    assert report.ok, report.fault
    assert sim_bus[2].get("Goal Position") == ticks(arm, "pitch", 0.5)
    assert sim_bus[3].get("Goal Position") == ticks(arm, "finger_l", 0.7)
