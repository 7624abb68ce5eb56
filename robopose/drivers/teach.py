"""Teach mode: release chosen joints, move them by hand, read the arm back as a pose.

The loop of RoboPlus Motion and pypot: torque off on some joints, pose them by hand, capture.
Joints that keep torque hold where they are; capturing never writes a goal.
"""

from __future__ import annotations

from collections.abc import Sequence

from robopose.drivers.link import ArmLink
from robopose.model import Pose


def release(link: ArmLink, joints: Sequence[str] | None = None) -> list[str]:
    """Torque off on ``joints`` (all servoed joints by default); returns the names released.
    The others get torque on without moving (Goal := Present first)."""
    chosen = [s.joint for s in link.select(joints)]
    keep = [s.joint for s in link.servos if s.joint not in chosen]
    if keep:
        link.torque_on(keep)
    link.torque_off(chosen)
    return chosen


def capture_pose(link: ArmLink, base: Pose | None = None, joints: Sequence[str] | None = None) -> Pose:
    """The measured pose [rad or m], clipped into the joint limits; with ``joints``, only those
    joints are taken from the servos and the rest from ``base`` (default: the zero pose)."""
    measured = link.read_pose(base)
    if joints is not None:
        base = base if base is not None else link.arm.tree.zero_pose()
        measured = base.replace({j: measured[j] for j in joints})
    return measured.clip(link.arm.tree)
