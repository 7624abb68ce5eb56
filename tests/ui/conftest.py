"""Arms built in code for the ui tests (the bundled configs are not needed to test drawing)."""

import math

import pytest

from robopose.model import Effector, Joint, JointKind, JointTree


def omx_tree() -> JointTree:
    """An OpenMANIPULATOR-X-like arm: yaw, three pitch joints and a prismatic gripper."""
    joints = [
        Joint("joint1", None, JointKind.REVOLUTE, (0, 0, 1), (0.012, 0, 0.017), lower=-math.pi,
              upper=math.pi),
        Joint("joint2", "joint1", JointKind.REVOLUTE, (0, 1, 0), (0, 0, 0.0595), lower=-2.05,
              upper=1.57),
        Joint("joint3", "joint2", JointKind.REVOLUTE, (0, 1, 0), (0.024, 0, 0.128), lower=-1.67,
              upper=1.53),
        Joint("joint4", "joint3", JointKind.REVOLUTE, (0, 1, 0), (0.124, 0, 0), lower=-1.8,
              upper=2.0),
        Joint("gripper", "joint4", JointKind.PRISMATIC, (0, 1, 0), (0.0817, 0.021, 0),
              lower=-0.010, upper=0.019),
    ]
    effectors = [Effector("end_effector", "joint4", (0.126, 0, 0)),
                 Effector("gripper", "gripper", (0.02, 0, 0))]
    return JointTree(joints, effectors)


def planar_tree() -> JointTree:
    """Three revolute joints about z in a row, effector ``tip``."""
    joints = [
        Joint("j1", None, JointKind.REVOLUTE, (0, 0, 1), (0, 0, 0), lower=-2.5, upper=2.5),
        Joint("j2", "j1", JointKind.REVOLUTE, (0, 0, 1), (0.1, 0, 0), lower=-2.5, upper=2.5),
        Joint("j3", "j2", JointKind.REVOLUTE, (0, 0, 1), (0.1, 0, 0), lower=-2.5, upper=2.5),
    ]
    return JointTree(joints, [Effector("tip", "j3", (0.08, 0, 0))])


@pytest.fixture
def omx() -> JointTree:
    return omx_tree()


@pytest.fixture
def planar() -> JointTree:
    return planar_tree()


def figure_arm():
    """A planar figure with two mirrored arms: l_* and r_* with sign −1, one pose in its library."""
    from robopose.model import Arm, MirrorPair

    joints = [Joint("waist", None, JointKind.REVOLUTE, (0, 0, 1), lower=-1.5, upper=1.5)]
    for side, y in (("l", 1), ("r", -1)):
        joints.append(Joint(f"{side}_shoulder", "waist", JointKind.REVOLUTE, (0, 0, 1),
                            (0, 0.1 * y, 0), lower=-2, upper=2))
        joints.append(Joint(f"{side}_elbow", f"{side}_shoulder", JointKind.REVOLUTE, (0, 0, 1),
                            (0.1, 0, 0), lower=-2, upper=2))
    effectors = [Effector(f"{s}_hand", f"{s}_elbow", (0.1, 0, 0)) for s in ("l", "r")]
    tree = JointTree(joints, effectors)
    mirror = (MirrorPair("l_shoulder", "r_shoulder", -1), MirrorPair("l_elbow", "r_elbow", -1))
    return Arm("figure", tree, mirror=mirror, poses=(("wave", tree.pose(l_shoulder=1.0)),))


def arm_of(tree):
    from robopose.model import Arm

    return Arm("test arm", tree)


@pytest.fixture
def omx_state():
    from robopose.ui.state import Layout, initial_state

    return initial_state(arm_of(omx_tree()), layout=Layout(1280, 800))


@pytest.fixture
def planar_state():
    from robopose.ui.state import Layout, initial_state

    return initial_state(arm_of(planar_tree()), layout=Layout(1280, 800))


@pytest.fixture
def figure_state():
    from robopose.ui.state import Layout, initial_state

    return initial_state(figure_arm(), layout=Layout(1280, 800))


@pytest.fixture(autouse=True)
def own_settings(tmp_path, monkeypatch):
    """The editor's settings (the recent-files list) go to a folder of the test's own, never
    the user's."""
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "settings"))
