"""robopose: pose, animate and drive servo robot arms.

The top-level names are the public API::

    import robopose

    arm = robopose.load_arm("configs/openmanipulator_x.yaml")
    start = arm.tree.zero_pose()
    result = robopose.solve(arm.tree, start, {"end_effector": [0.2, 0.0, 0.1]})
    robopose.forward(arm.tree, result.pose)   # {"end_effector": array([...]), ...}
"""

from robopose.config import load_arm, save_arm
from robopose.errors import (
    BusError,
    ConfigError,
    LimitError,
    ModelError,
    RoboposeError,
    ServoFault,
    ServoTimeout,
)
from robopose.model import Arm, Effector, Joint, JointKind, JointTree, Mimic, Pose, forward
from robopose.solver import BatchResult, IKResult, Ordering, SolveOptions, Target, solve, solve_many, step

__version__ = "0.1.0"

__all__ = [
    "Arm",
    "BatchResult",
    "BusError",
    "ConfigError",
    "Effector",
    "IKResult",
    "Joint",
    "JointKind",
    "JointTree",
    "LimitError",
    "Mimic",
    "ModelError",
    "Ordering",
    "Pose",
    "RoboposeError",
    "ServoFault",
    "ServoTimeout",
    "SolveOptions",
    "Target",
    "forward",
    "load_arm",
    "save_arm",
    "solve",
    "solve_many",
    "step",
]
