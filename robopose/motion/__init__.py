"""Motion: poses become key frames, key frames a timeline, a timeline a checked motion.

Pure numpy over :mod:`robopose.model`; no files and no drawing. The editor edits
:class:`Timeline` values, the driver samples them and plans soft starts and stops with
:func:`plan_transition`, and the CLI runs :func:`check` and :func:`retime`.
"""

from robopose.motion.animation import Animation, Loop
from robopose.motion.cartesian import LinePath, PathError, PathFailure, StraightPaths
from robopose.motion.interpolation import Interpolation
from robopose.motion.key_reduction import KeyReduction, joint_tolerances, reduce_keys
from robopose.motion.markers import Marker
from robopose.motion.poses import PartialPose, PoseLibrary
from robopose.motion.preflight import (
    DEFAULT_RATE_HZ,
    Excess,
    JointSummary,
    PreflightReport,
    Quantity,
    check,
)
from robopose.motion.retime import RetimeResult, Stretch, retime
from robopose.motion.tangents import Tangent, TangentMap, TangentMode
from robopose.motion.timeline import Keyframe, KeyTangent, Timeline, uniform_times
from robopose.motion.transition import (
    Profile,
    Transition,
    plan_soft_start,
    plan_soft_stop,
    plan_transition,
)
from robopose.motion.turns import Turn

__all__ = [
    "DEFAULT_RATE_HZ",
    "Animation",
    "Excess",
    "Interpolation",
    "JointSummary",
    "KeyReduction",
    "KeyTangent",
    "Keyframe",
    "LinePath",
    "Loop",
    "Marker",
    "PartialPose",
    "PathError",
    "PathFailure",
    "PoseLibrary",
    "PreflightReport",
    "Profile",
    "Quantity",
    "RetimeResult",
    "StraightPaths",
    "Stretch",
    "Tangent",
    "TangentMap",
    "TangentMode",
    "Timeline",
    "Transition",
    "Turn",
    "check",
    "joint_tolerances",
    "plan_soft_start",
    "plan_soft_stop",
    "plan_transition",
    "reduce_keys",
    "retime",
    "uniform_times",
]
