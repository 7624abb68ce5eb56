"""The arms the IK benchmark runs on, built in code so it does not depend on config files, except
``omx2``, which is the bundled OpenMANIPULATOR-X config exactly as the editor loads it.

Each case is a :class:`~robopose.model.JointTree` plus, for serial chains, the same kinematics as
an ikpy chain (URDF-style links) and as a roboticstoolbox ETS (:func:`rtb_ets`, checked against
robopose's forward kinematics by :func:`check_rtb`) so every solver sees identical arms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robopose.model import Effector, Joint, JointKind, JointTree

CONFIGS = Path(__file__).resolve().parent.parent / "configs"


@dataclass(frozen=True)
class Case:
    """One benchmark arm: its tree, the effectors to target and whether ikpy can run it."""

    name: str
    tree: JointTree
    effectors: tuple[str, ...]
    serial: bool


def openmanipulator_x() -> Case:
    """ROBOTIS OpenMANIPULATOR-X, kinematics as in its URDF (gripper left out)."""
    y = (0.0, 1.0, 0.0)
    joints = [
        Joint("joint1", None, origin_xyz=(0.012, 0.0, 0.0), lower=-math.pi, upper=math.pi),
        Joint("joint2", "joint1", axis=y, origin_xyz=(0.0, 0.0, 0.0595), lower=-1.5, upper=1.5),
        Joint("joint3", "joint2", axis=y, origin_xyz=(0.024, 0.0, 0.128), lower=-1.5, upper=1.4),
        Joint("joint4", "joint3", axis=y, origin_xyz=(0.124, 0.0, 0.0), lower=-1.7, upper=1.97),
    ]
    tree = JointTree(joints, [Effector("end_effector", "joint4", (0.126, 0.0, 0.0))])
    return Case("omx", tree, ("end_effector",), True)


def openmanipulator_x_both() -> Case:
    """The bundled OpenMANIPULATOR-X config as loaded (servo-clipped limits, gripper slide), both
    effectors targeted, as users place targets in the editor."""
    from robopose import load_arm

    tree = load_arm(CONFIGS / "openmanipulator_x.yaml").tree
    return Case("omx2", tree, ("end_effector", "gripper"), False)


def planar_chain() -> Case:
    """A planar 10-link chain: base ±π, every other joint ±2.0 rad."""
    lengths = (0.15, 0.14, 0.13, 0.12, 0.11, 0.10, 0.09, 0.07, 0.05, 0.04)
    joints = []
    for i in range(len(lengths)):
        limit = math.pi if i == 0 else 2.0
        origin = (lengths[i - 1], 0.0, 0.0) if i else (0.0, 0.0, 0.0)
        parent = f"j{i - 1}" if i else None
        joints.append(Joint(f"j{i}", parent, origin_xyz=origin, lower=-limit, upper=limit))
    tree = JointTree(joints, [Effector("tip", "j9", (lengths[-1], 0.0, 0.0))])
    return Case("chain10", tree, ("tip",), True)


def planar_tree() -> Case:
    """A planar figure: a waist, a 0.4 m torso and two 4-link arms, both hands targeted."""
    lengths = (0.25, 0.20, 0.15, 0.10)
    limits = (2.6, 2.0, 2.0, 2.0)
    joints = [Joint("waist", None, lower=-math.pi / 2, upper=math.pi / 2)]
    effectors = [Effector("head", "waist", (0.0, 0.5, 0.0))]
    for side, sign in (("l", -1.0), ("r", 1.0)):
        parent = "waist"
        for i, part in enumerate(("shoulder", "elbow", "wrist", "hand")):
            origin = (sign * 0.1, 0.4, 0.0) if i == 0 else (sign * lengths[i - 1], 0.0, 0.0)
            name = f"{side}_{part}"
            joints.append(Joint(name, parent, origin_xyz=origin, lower=-limits[i], upper=limits[i]))
            parent = name
        effectors.append(Effector(f"{side}_hand", parent, (sign * lengths[-1], 0.0, 0.0)))
    return Case("tree", JointTree(joints, effectors), ("l_hand", "r_hand"), False)


def scara() -> Case:
    """A SCARA-like arm: two horizontal links, a quill sliding down 0–0.2 m, a wrist with a tool."""
    joints = [
        Joint("j1", None, origin_xyz=(0.0, 0.0, 0.35), lower=-2.6, upper=2.6),
        Joint("j2", "j1", origin_xyz=(0.25, 0.0, 0.0), lower=-2.4, upper=2.4),
        Joint("lift", "j2", JointKind.PRISMATIC, axis=(0.0, 0.0, -1.0), origin_xyz=(0.2, 0.0, 0.0),
              lower=0.0, upper=0.2),
        Joint("wrist", "lift", lower=-math.pi, upper=math.pi),
    ]
    tree = JointTree(joints, [Effector("tool", "wrist", (0.05, 0.0, -0.03))])
    return Case("scara", tree, ("tool",), True)


CASES = {
    c.name: c for c in (openmanipulator_x(), planar_chain(), planar_tree(), scara(), openmanipulator_x_both())
}


def ikpy_chain(tree: JointTree, effector: str):
    """The ikpy Chain of a serial ``tree`` ending at ``effector``, joint for joint."""
    from ikpy.chain import Chain
    from ikpy.link import OriginLink, URDFLink

    links = [OriginLink()]
    for joint in tree.joints:
        axis = np.array(joint.axis)
        prismatic = joint.kind is JointKind.PRISMATIC
        links.append(
            URDFLink(
                name=joint.name,
                origin_translation=np.array(joint.origin_xyz),
                origin_orientation=np.array(joint.origin_rpy),
                rotation=None if prismatic else axis,
                translation=axis if prismatic else None,
                bounds=(joint.lower, joint.upper),
                joint_type="prismatic" if prismatic else "revolute",
            )
        )
    point = tree.effector(effector).point
    links.append(
        URDFLink(
            name=effector,
            origin_translation=np.array(point),
            origin_orientation=np.zeros(3),
            joint_type="fixed",
        )
    )
    mask = [False] + [True] * len(tree) + [False]
    return Chain(links, active_links_mask=mask, name=effector)


def rtb_ets(tree: JointTree, effector: str):
    """roboticstoolbox's ETS of the chain from the base of a serial ``tree`` to ``effector``:
    per joint its origin (xyz, rpy) as a constant transform, then its motion (a rotation or a
    slide along the joint's axis, turned onto z when it is not a coordinate axis), with the limits
    in force; the effector's point last. :func:`check_rtb` compares its FK with robopose's."""
    from roboticstoolbox import ET, ETS

    eff = tree.effector(effector)
    chain = tree.chain(eff.joint)
    parts = []
    for name in chain:
        i = tree.index(name)
        joint = tree.joints[i]
        origin = np.array(tree.origins[i])
        if not np.allclose(origin, np.eye(4)):
            parts.append(ET.SE3(origin))
        if joint.kind is JointKind.FIXED:
            continue
        axis = np.array(joint.axis, dtype=float)
        qlim = [float(tree.lower[i]), float(tree.upper[i])]
        revolute = joint.kind is JointKind.REVOLUTE
        along = [k for k in range(3) if abs(axis[k]) == 1.0]
        if along and (qlim[0] > -1e9 or not revolute):
            k = along[0]
            make = (ET.Rx, ET.Ry, ET.Rz)[k] if revolute else (ET.tx, ET.ty, ET.tz)[k]
            parts.append(make(qlim=qlim, flip=bool(axis[k] < 0.0)))
            continue
        # a general axis: turn it onto z, move about z, turn back
        z = np.array([0.0, 0.0, 1.0])
        v = np.cross(z, axis)
        s, c = np.linalg.norm(v), float(np.dot(z, axis))
        if s < 1e-12:
            turn = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
        else:
            k_ = v / s
            kx = np.array([[0, -k_[2], k_[1]], [k_[2], 0, -k_[0]], [-k_[1], k_[0], 0]])
            turn = np.eye(3) + s * kx + (1 - c) * kx @ kx
        onto, back = np.eye(4), np.eye(4)
        onto[:3, :3], back[:3, :3] = turn, turn.T
        parts += [ET.SE3(onto), (ET.Rz if revolute else ET.tz)(qlim=qlim), ET.SE3(back)]
    point = np.array(eff.point, dtype=float)
    if np.any(point):
        parts.append(ET.SE3(np.block([[np.eye(3), point[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])))
    return ETS(parts), tuple(tree.index(n) for n in chain if tree.joint(n).kind is not JointKind.FIXED)


def check_rtb(tree: JointTree, effector: str, ets, columns, samples: int = 200, seed: int = 0) -> float:
    """The largest distance [m] between robopose's and the ETS's effector position over random
    in-limit poses (the benchmark refuses to time a peer that disagrees by more than 1e-9 m)."""
    from robopose.model import forward

    rng = np.random.default_rng(seed)
    lo, hi = np.maximum(tree.lower, -math.pi), np.minimum(tree.upper, math.pi)
    worst = 0.0
    for _ in range(samples):
        q = tree.clip(rng.uniform(lo, hi))
        theirs = np.asarray(ets.eval(q[list(columns)]))[:3, 3]
        worst = max(worst, float(np.linalg.norm(theirs - forward(tree, q)[effector])))
    return worst
