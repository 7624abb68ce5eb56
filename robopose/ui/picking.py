"""What is under the cursor: joints, effectors and targets in screen space; numpy only."""

from __future__ import annotations

import numpy as np

from robopose.ui.camera import Camera
from robopose.ui.geometry import ArmGeometry
from robopose.ui.state import Document

PICK_RADIUS = 14.0  # [px] how close the cursor must be to grab a joint or a target


def _nearest(points: np.ndarray, x: float, y: float) -> tuple[int, float]:
    if len(points) == 0:
        return -1, float("inf")
    d = np.hypot(points[:, 0] - x, points[:, 1] - y)
    i = int(np.argmin(d))
    return i, float(d[i])


def joint_at(
    camera: Camera, geo: ArmGeometry, x: float, y: float, radius: float = PICK_RADIUS
) -> str | None:
    """The movable joint drawn nearest to pixel (x, y) within ``radius``, else None."""
    movable = [i for i, j in enumerate(geo.tree.joints) if j.movable]
    if not movable:
        return None
    i, d = _nearest(camera.project(geo.positions[movable]), x, y)
    return geo.tree.joints[movable[i]].name if d <= radius else None


def target_at(
    camera: Camera, doc: Document, x: float, y: float, radius: float = PICK_RADIUS
) -> str | None:
    """The effector whose target is drawn nearest to (x, y) within ``radius``, else None."""
    if not doc.targets:
        return None
    points = camera.project(np.array([t.position for t in doc.targets]))
    i, d = _nearest(points, x, y)
    return doc.targets[i].effector if d <= radius else None


def nearest_effector(camera: Camera, geo: ArmGeometry, x: float, y: float) -> str | None:
    """The effector drawn nearest to (x, y), at any distance; None for an arm without any."""
    if len(geo.effectors) == 0:
        return None
    i, _ = _nearest(camera.project(geo.effectors), x, y)
    return geo.tree.effector_names[i]
