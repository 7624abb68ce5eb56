"""The arm model: joints, the joint tree, poses, forward kinematics and the servo map.

Depends on numpy only; every other layer of robopose builds on these types.
"""

from robopose.model.arm import Arm, BusSpec, MirrorPair, ServoSpec
from robopose.model.joint import Effector, Joint, JointKind, Mimic
from robopose.model.kinematics import effector_positions, forward, joint_frames
from robopose.model.pose import Pose
from robopose.model.servo_models import SERVO_MODELS, ServoModel, servo_model
from robopose.model.tree import JointTree

__all__ = [
    "SERVO_MODELS",
    "Arm",
    "BusSpec",
    "Effector",
    "Joint",
    "JointKind",
    "JointTree",
    "Mimic",
    "MirrorPair",
    "Pose",
    "ServoModel",
    "ServoSpec",
    "effector_positions",
    "forward",
    "joint_frames",
    "servo_model",
]
