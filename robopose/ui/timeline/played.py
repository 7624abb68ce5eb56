"""The motion as the arm would play it: straight-line segments solved, for drawing and scrubbing.

An animation's straight-line segments (:mod:`robopose.motion.cartesian`) are joint values solved
along the line, not the timeline's joint-space curve between the keys; the playhead's pose, the
onion ghosts and the curves view show those. A line the arm cannot follow has no played motion:
there the editor falls back to the joint-space curve, and the pre-flight marks the place
(:func:`robopose.ui.timeline.state.line_mark`), so a file with such a line still opens and can be
fixed.
"""

from __future__ import annotations

import numpy as np

from robopose.model import Pose
from robopose.motion import Animation, PathError
from robopose.motion.cartesian import solve_line


def played_samples(animation: Animation, times: np.ndarray) -> np.ndarray:
    """Joint values (T, N) at ``times`` [s] as played; the joint-space timeline's where a
    straight line cannot be followed."""
    try:
        return animation.sample_many(times)
    except PathError:
        return animation.timeline.sample_many(times)


def played_pose(animation: Animation, t: float) -> Pose:
    """The pose at timeline time ``t`` [s] as played (see :func:`played_samples`)."""
    try:
        return animation.sample(t)
    except PathError:
        return animation.timeline.sample(t)


def line_failure(animation: Animation) -> PathError | None:
    """The first straight-line segment of ``animation`` the arm cannot follow, or None."""
    for segment, path in animation.paths.items():
        try:
            solve_line(animation.timeline, segment, path)  # kept for the samples that follow
        except PathError as exc:
            return exc
    return None
