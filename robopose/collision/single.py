"""The one-pose clearance query in plain Python floats, for per-frame and per-sample use.

A numpy operation costs about a microsecond whatever its size, and one pose of a small arm
needs a few hundred of them; the same arithmetic on Python floats, with pairs whose bounding
spheres are already farther apart than the answer skipped, is an order of magnitude faster.
It covers capsules (and spheres) against each other, the floor and keep-out boxes; an arm with
box-shaped links takes the batch path. Rotations are row-major 9-tuples, lengths in [m].
"""

from __future__ import annotations

import itertools
import math
from typing import cast

from robopose.model import JointKind, JointTree
from robopose.model.transforms import Mat3, Vec3, mat3_apply, mat3_mul

_IDENTITY: Mat3 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
_REVOLUTE, _PRISMATIC = JointKind.REVOLUTE, JointKind.PRISMATIC


def _rotate_about(r: Mat3, column: int, c: float, s: float) -> Mat3:
    """``r @ Rot(e_column, θ)`` for cos θ = c, sin θ = s: two columns mix, one stays."""
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = r
    if column == 0:
        return (r0, c * r1 + s * r2, c * r2 - s * r1, r3, c * r4 + s * r5, c * r5 - s * r4,
                r6, c * r7 + s * r8, c * r8 - s * r7)
    if column == 1:
        return (c * r0 - s * r2, r1, s * r0 + c * r2, c * r3 - s * r5, r4, s * r3 + c * r5,
                c * r6 - s * r8, r7, s * r6 + c * r8)
    return (c * r0 + s * r1, c * r1 - s * r0, r2, c * r3 + s * r4, c * r4 - s * r3, r5,
            c * r6 + s * r7, c * r7 - s * r6, r8)


def segment_distance(p1, q1, p2, q2) -> float:
    """Distance [m] between segments (the closed form of ``geometry.segment_segment``)."""
    d1x, d1y, d1z = q1[0] - p1[0], q1[1] - p1[1], q1[2] - p1[2]
    d2x, d2y, d2z = q2[0] - p2[0], q2[1] - p2[1], q2[2] - p2[2]
    rx, ry, rz = p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]
    a = d1x * d1x + d1y * d1y + d1z * d1z
    e = d2x * d2x + d2y * d2y + d2z * d2z
    f = d2x * rx + d2y * ry + d2z * rz
    if a <= 1e-30 and e <= 1e-30:
        s = t = 0.0
    elif a <= 1e-30:
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    else:
        c = d1x * rx + d1y * ry + d1z * rz
        if e <= 1e-30:
            s, t = min(max(-c / a, 0.0), 1.0), 0.0
        else:
            b = d1x * d2x + d1y * d2y + d1z * d2z
            denom = a * e - b * b
            s = min(max((b * f - c * e) / denom, 0.0), 1.0) if denom > 1e-12 * a * e + 1e-60 else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                s, t = min(max(-c / a, 0.0), 1.0), 0.0
            elif t > 1.0:
                s, t = min(max((b - c) / a, 0.0), 1.0), 1.0
    x = rx + s * d1x - t * d2x
    y = ry + s * d1y - t * d2y
    z = rz + s * d1z - t * d2z
    return math.sqrt(x * x + y * y + z * z)


def _box_excess(p, d, h, t: float) -> float:
    total = 0.0
    for k in range(3):
        v = abs(p[k] + t * d[k]) - h[k]
        if v > 0.0:
            total += v * v
    return total


def segment_box_distance(p, d, h) -> float:
    """Signed distance [m] from segment ``p + t d`` (box frame) to a box of half extents ``h``;
    the scalar form of ``geometry.segment_box``."""
    knots = [0.0, 1.0]
    for k in range(3):
        if abs(d[k]) > 1e-15:
            for bound in (h[k], -h[k]):
                t = (bound - p[k]) / d[k]
                if 0.0 < t < 1.0:
                    knots.append(t)
    knots.sort()
    best = min(_box_excess(p, d, h, 0.0), _box_excess(p, d, h, 1.0))
    for lo, hi in itertools.pairwise(knots):
        mid = 0.5 * (lo + hi)
        num = den = 0.0
        for k in range(3):
            x = p[k] + mid * d[k]
            if x > h[k]:
                num += d[k] * (p[k] - h[k])
                den += d[k] * d[k]
            elif x < -h[k]:
                num += d[k] * (p[k] + h[k])
                den += d[k] * d[k]
        t = min(max(-num / den, lo), hi) if den > 0.0 else mid
        best = min(best, _box_excess(p, d, h, t), _box_excess(p, d, h, hi))
    if best > 0.0:
        return math.sqrt(best)
    lines = [(d[k], p[k] - h[k]) for k in range(3)] + [(-d[k], -p[k] - h[k]) for k in range(3)]
    candidates = [0.0, 1.0]
    for i in range(6):
        for j in range(i + 1, 6):
            ds = lines[i][0] - lines[j][0]
            if abs(ds) > 1e-15:
                t = (lines[j][1] - lines[i][1]) / ds
                if 0.0 < t < 1.0:
                    candidates.append(t)
    return min(0.0, min(max(m * t + c for m, c in lines) for t in candidates))


class SinglePose:
    """Per-arm float constants of the one-pose query; built by ``CollisionChecker``."""

    def __init__(self, tree: JointTree, capsules, cc, cf, cb, floor, boxes) -> None:
        """``capsules``: (frame, start, end, radius) per capsule; ``cc``/``cf``/``cb``: capsule
        pairs, capsules against the floor, (capsule, box) pairs; ``boxes``: (rotation 9-tuple,
        centre, half extents) of the keep-out boxes in the base frame."""
        self.joints = []
        for i, joint in enumerate(tree.joints):
            origin = tree.origins[i]
            r0 = cast(Mat3, tuple(float(v) for v in origin[:3, :3].ravel()))
            t0 = cast(Vec3, tuple(float(v) for v in origin[:3, 3]))
            axis = cast(Vec3, tuple(float(v) for v in tree.axes[i]))
            column = next((k for k in range(3) if abs(axis[k]) == 1.0), None)
            axial = (column, axis[column]) if r0 == _IDENTITY and column is not None else None
            shift = mat3_apply(r0, axis)
            self.joints.append((int(tree.parent_indices[i]) + 1, joint.kind,
                                None if r0 == _IDENTITY else r0, t0, axis, axial, shift))
        self.capsules = []
        for frame, a, b, radius in capsules:
            a, b = tuple(map(float, a)), tuple(map(float, b))
            reach = 0.5 * math.dist(a, b) + float(radius)  # bounding sphere about the middle
            self.capsules.append((int(frame), None if a == (0.0, 0.0, 0.0) else a, b,
                                  float(radius), reach))
        self.cc = [(int(i), int(j)) for i, j in cc]
        self.cf = [int(i) for i in cf]
        self.cb = [(int(i), int(j)) for i, j in cb]
        self.floor = floor
        # Each box also with its bounding sphere's radius: half its diagonal [m].
        self.boxes = [(rot, middle, half, math.sqrt(sum(h * h for h in half)))
                      for rot, middle, half in boxes]

    def _frames(self, q) -> list[tuple[Mat3, tuple[float, float, float]]]:
        """Rotation and position of the base and each link for joint values ``q`` (floats)."""
        frames = [(_IDENTITY, (0.0, 0.0, 0.0))]
        append = frames.append
        for (parent, kind, r0, t0, axis, axial, shift), qi in zip(self.joints, q):
            rp, (tx, ty, tz) = frames[parent]
            x, y, z = t0
            t = (tx + rp[0] * x + rp[1] * y + rp[2] * z, ty + rp[3] * x + rp[4] * y + rp[5] * z,
                 tz + rp[6] * x + rp[7] * y + rp[8] * z)
            if kind is _REVOLUTE and axial is not None:
                angle = qi * axial[1]
                r = _rotate_about(rp, axial[0], math.cos(angle), math.sin(angle))
            elif kind is _REVOLUTE:
                c, s = math.cos(qi), math.sin(qi)
                x, y, z = axis
                k = 1.0 - c
                rot = (k * x * x + c, k * x * y - s * z, k * x * z + s * y,
                       k * x * y + s * z, k * y * y + c, k * y * z - s * x,
                       k * x * z - s * y, k * y * z + s * x, k * z * z + c)
                r = mat3_mul(rp, rot if r0 is None else mat3_mul(r0, rot))
            else:
                r = rp if r0 is None else mat3_mul(rp, r0)
                if kind is _PRISMATIC:
                    x, y, z = shift[0] * qi, shift[1] * qi, shift[2] * qi
                    t = (t[0] + rp[0] * x + rp[1] * y + rp[2] * z,
                         t[1] + rp[3] * x + rp[4] * y + rp[5] * z,
                         t[2] + rp[6] * x + rp[7] * y + rp[8] * z)
            append((r, t))
        return frames

    def _ends(self, q) -> list:
        """Per capsule: world start, end, radius, bounding-sphere centre and reach."""
        frames = self._frames(q.tolist() if hasattr(q, "tolist") else [float(v) for v in q])
        ends: list[tuple] = []
        append = ends.append
        for frame, a, b, radius, reach in self.capsules:
            r, t = frames[frame]
            x, y, z = b
            pb = (t[0] + r[0] * x + r[1] * y + r[2] * z, t[1] + r[3] * x + r[4] * y + r[5] * z,
                  t[2] + r[6] * x + r[7] * y + r[8] * z)
            if a is None:  # starts at its link's origin, as every default capsule does
                pa = t
            else:
                x, y, z = a
                pa = (t[0] + r[0] * x + r[1] * y + r[2] * z,
                      t[1] + r[3] * x + r[4] * y + r[5] * z,
                      t[2] + r[6] * x + r[7] * y + r[8] * z)
            append((pa, pb, radius, (0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]),
                                     0.5 * (pa[2] + pb[2])), reach))
        return ends

    def clearance(self, q, stop_below: float = -math.inf, ignore_above: float = math.inf) -> float:
        """The smallest signed distance [m] over all counted pairs in pose ``q``.

        Pairs are taken nearest bounding sphere first, and the walk stops once the next bound
        is no better than the best distance found (or than ``ignore_above``, when only
        distances below it matter: the result is then a value above it, not the exact
        minimum). Returns early with a value ≤ ``stop_below`` once a pair is that close.
        """
        ends = self._ends(q)
        best = math.inf
        floor = self.floor
        for i in self.cf:
            pa, pb, radius = ends[i][:3]
            d = (pa[2] if pa[2] < pb[2] else pb[2]) - floor - radius
            if d < best:
                best = d
        if best <= stop_below:
            return best
        limit = best if best < ignore_above else ignore_above
        dist = math.dist
        todo = []
        for i, j in self.cc:
            a, b = ends[i], ends[j]
            bound = dist(a[3], b[3]) - a[4] - b[4]
            if bound < limit:
                todo.append((bound, i, j, -1))
        for i, j in self.cb:
            rot, middle, half, box_reach = self.boxes[j]
            centre, reach = ends[i][3], ends[i][4]
            if dist(centre, middle) - box_reach - reach >= limit:
                continue  # the bounding spheres already clear it
            x, y, z = centre[0] - middle[0], centre[1] - middle[1], centre[2] - middle[2]
            # The box's signed distance is 1-Lipschitz: no point of the capsule is deeper than
            # its value at the centre minus the reach (negative inside, so deep pairs count).
            u = abs(rot[0] * x + rot[3] * y + rot[6] * z) - half[0]
            v = abs(rot[1] * x + rot[4] * y + rot[7] * z) - half[1]
            w = abs(rot[2] * x + rot[5] * y + rot[8] * z) - half[2]
            if u > 0.0 or v > 0.0 or w > 0.0:
                u, v, w = max(u, 0.0), max(v, 0.0), max(w, 0.0)
                bound = math.sqrt(u * u + v * v + w * w) - reach
            else:
                bound = max(u, v, w) - reach
            if bound < limit:
                todo.append((bound, i, -1, j))
        todo.sort()
        for bound, i, j, box in todo:
            if bound >= best or bound >= ignore_above:
                break
            pa, pb, radius = ends[i][:3]
            if box < 0:
                b = ends[j]
                d = segment_distance(pa, pb, b[0], b[1]) - radius - b[2]
            else:
                d = self._capsule_box(pa, pb, box) - radius
            if d < best:
                best = d
                if best <= stop_below:
                    return best
        return best

    def _capsule_box(self, pa, pb, box: int) -> float:
        """Signed distance [m] from the segment ``pa``–``pb`` to keep-out box ``box``."""
        rot, middle, half, _ = self.boxes[box]
        ax, ay, az = pa[0] - middle[0], pa[1] - middle[1], pa[2] - middle[2]
        dx, dy, dz = pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]
        p = (rot[0] * ax + rot[3] * ay + rot[6] * az, rot[1] * ax + rot[4] * ay + rot[7] * az,
             rot[2] * ax + rot[5] * ay + rot[8] * az)
        d = (rot[0] * dx + rot[3] * dy + rot[6] * dz, rot[1] * dx + rot[4] * dy + rot[7] * dz,
             rot[2] * dx + rot[5] * dy + rot[8] * dz)
        return segment_box_distance(p, d, half)
