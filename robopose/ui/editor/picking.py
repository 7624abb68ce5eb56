"""What is under the cursor: joints, effectors, targets and their arrows in screen space."""

from __future__ import annotations

import math

import numpy as np

from robopose.model import JointTree
from robopose.ui.document import Document
from robopose.ui.draw.aim import arrow_length, arrow_tip
from robopose.ui.draw.camera import Camera
from robopose.ui.draw.geometry import ArmGeometry

PICK_RADIUS = 14.0  # [px] how close the cursor must be to grab a joint or a target
LINK_RADIUS = 8.0  # [px] how close to a link's centre line the cursor must be to grab it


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


def link_joint_at(
    camera: Camera, geo: ArmGeometry, x: float, y: float, radius: float = LINK_RADIUS
) -> str | None:
    """The movable joint that swings the link under (x, y): the joint the link starts from.

    Grabbing a forearm turns the elbow; None when no link is within ``radius`` [px] or the link
    hangs off the base or a fixed joint.
    """
    links = [lk for lk in geo.links if lk.source >= 0 and geo.tree.joints[lk.source].movable]
    if not links:
        return None
    a = camera.project(np.array([lk.start for lk in links]))
    b = camera.project(np.array([lk.end for lk in links]))
    p = np.array([x, y])
    d = b - a
    length2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-12)
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / length2, 0.0, 1.0)
    dist = np.linalg.norm(a + t[:, None] * d - p, axis=1)
    k = int(np.argmin(dist))
    return geo.tree.joints[links[k].source].name if dist[k] <= radius else None


def arrow_at(camera: Camera, doc: Document, x: float, y: float, radius: float = PICK_RADIUS) -> str | None:
    """The effector whose target's direction arrow has its tip nearest (x, y) within ``radius``."""
    aimed = [t for t in doc.targets if t.direction is not None]
    if not aimed:
        return None
    tips = camera.project(np.array([arrow_tip(doc.tree, t.position, t.direction) for t in aimed
                                    if t.direction is not None]))
    i, d = _nearest(tips, x, y)
    return aimed[i].effector if d <= radius else None


def direction_on_sphere(camera: Camera, tree: JointTree, centre, x: float, y: float,
                        front: bool) -> tuple[float, float, float]:
    """The unit direction from ``centre`` [m] to the point of the arrow's sphere under (x, y).

    The cursor's point in the view plane through ``centre`` is lifted onto the sphere of the
    arrow's length, on the side towards the eye when ``front`` (else away from it); past the
    sphere's outline the direction lies in the view plane.
    """
    radius = arrow_length(tree)
    c = np.asarray(centre, dtype=float)
    offset = camera.unproject(x, y, c) - c
    back = camera.back
    offset = offset - back * float(offset @ back)  # in the view plane
    n = float(np.linalg.norm(offset))
    if n >= radius:
        d = offset / n
    else:
        lift = math.sqrt(radius * radius - n * n)
        d = (offset + (lift if front else -lift) * back) / radius
    d = d / float(np.linalg.norm(d))
    return (float(d[0]), float(d[1]), float(d[2]))
