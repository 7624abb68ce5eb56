"""A recording made in the hardware panel becomes the animation on the timeline.

Pure: the samples the session gathered (:class:`~robopose.drivers.Recording`) are reduced to
key frames per joint within the panel's tolerance (:func:`robopose.motion.reduce_keys`) and
replace the timeline's key frames as one undo step; the file, the loop and the pose library
stay, so Ctrl+Z brings the key frames from before back and Ctrl+E saves the recording.
"""

from __future__ import annotations

import math
from dataclasses import replace

from robopose.drivers import Recording
from robopose.errors import ModelError
from robopose.motion import joint_tolerances, reduce_keys
from robopose.ui.timeline.state import TimelineState, edited


def keyed_recording(ts: TimelineState, recording: Recording, tolerance: float) -> TimelineState:
    """``ts`` with ``recording`` as its key frames, reduced within ``tolerance`` (degrees for
    revolute joints, millimetres for prismatic ones); the playhead goes to the start."""
    animation = ts.animation
    tree = animation.tree
    joints = tuple(j for j in recording.joints if j in tree.independent)
    columns = [recording.joints.index(j) for j in joints]
    if not joints or recording.samples < 2:
        return replace(ts, message="the recording has nothing to key")
    tol = joint_tolerances(tree, joints, math.radians(tolerance), tolerance * 1e-3)
    try:
        reduction = reduce_keys(tree, joints, recording.times, recording.values[:, columns], tol)
        timeline = reduction.timeline.with_library(animation.library)
    except ModelError as exc:
        return replace(ts, message=f"the recording could not be keyed: {exc}")
    message = (f"recorded {recording.duration:.1f} s ({recording.samples} samples): "
               f"{reduction.total_keys} joint keys in {len(timeline)} key frames within "
               f"{tolerance:g}° / {tolerance:g} mm; Ctrl+Z brings the key frames before back")
    return edited(ts, animation.with_timeline(timeline), message, playhead=0.0, selected=None)
