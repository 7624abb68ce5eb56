"""Arms and hypothesis strategies shared by the motion tests."""

from __future__ import annotations

from hypothesis import strategies as st

from robopose.model import Arm, JointTree, ServoSpec
from robopose.motion import Interpolation, Keyframe, PartialPose, Timeline
from tests.helpers import scara

TREE: JointTree = scara()  # shoulder, elbow (rad), lift (prismatic, m), wrist (rad)


def capped_arm(tree: JointTree = TREE, velocity: float = 2.0, acceleration: float | None = 8.0) -> Arm:
    """An arm with one XL430 per joint and the same caps everywhere (prismatic: a tenth)."""
    servos = []
    for i, joint in enumerate(tree.joints):
        scale = 0.1 if joint.kind.value == "prismatic" else 1.0
        servos.append(ServoSpec(joint.name, i + 1, "XL430-W250", ratio=20.0 if scale < 1 else 1.0,
                                max_velocity=velocity * scale,
                                max_acceleration=None if acceleration is None else acceleration * scale))
    return Arm("test arm", tree, tuple(servos))


def _value(tree: JointTree, name: str):
    j = tree.joint(name)
    return st.floats(j.lower, j.upper, allow_nan=False)


@st.composite
def partial_poses(draw, tree: JointTree = TREE, full: bool = False):
    names = list(tree.names) if full else draw(
        st.lists(st.sampled_from(tree.names), min_size=1, max_size=len(tree), unique=True))
    return PartialPose(tree, {n: draw(_value(tree, n)) for n in names})


@st.composite
def timelines(draw, tree: JointTree = TREE, interpolations=tuple(Interpolation), masked: bool = True,
              holds: bool = True, min_keys: int = 2, max_keys: int = 6, min_gap: float = 0.05):
    """Timelines with in-limit keys; the first key is full, later ones masked if ``masked``."""
    count = draw(st.integers(min_keys, max_keys))
    t = draw(st.floats(0.0, 1.0))
    keys = []
    for i in range(count):
        pose = draw(partial_poses(tree, full=(i == 0 or not masked)))
        hold = draw(st.sampled_from([0.0, 0.0, 0.2, 0.5])) if holds else 0.0
        keys.append(Keyframe(t, pose, draw(st.sampled_from(interpolations)), hold))
        t += hold + draw(st.floats(min_gap, 2.0))
    return Timeline(tree, keys)
