"""World geometry of arms at poses: positions, rails, arcs, limit flags, planar detection."""

import math

import numpy as np
import pytest

from robopose.model import Effector, Joint, JointKind, JointTree, forward
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.draw.geometry import LimitSide, arm_geometry, default_camera, planar_normal


def test_positions_and_links_of_a_planar_arm(planar):
    geo = arm_geometry(planar, planar.pose(j1=math.pi / 2))
    np.testing.assert_allclose(geo.positions, [[0, 0, 0], [0, 0.1, 0], [0, 0.2, 0]], atol=1e-12)
    np.testing.assert_allclose(geo.effectors, [[0, 0.28, 0]], atol=1e-12)
    # j1 sits on the base (no link), j2 and j3 hang off their parents, plus the effector link
    assert [lk.joint for lk in geo.links] == [1, 2, 2]


def test_effectors_match_forward_kinematics(omx):
    pose = omx.pose(joint1=0.4, joint2=-0.5, joint3=0.3, joint4=1.0, gripper=0.01)
    geo = arm_geometry(omx, pose)
    for name, xyz in forward(omx, pose).items():
        np.testing.assert_allclose(geo.effectors[omx.effector_index(name)], xyz)


def test_prismatic_mount_rail_and_slider(omx):
    pose = omx.pose(gripper=0.015)
    geo = arm_geometry(omx, pose)
    i = omx.index("gripper")
    np.testing.assert_allclose(geo.positions[i] - geo.mounts[i], geo.axes[i] * 0.015)
    lo, hi = geo.prismatic_rail(i)
    np.testing.assert_allclose(hi - lo, geo.axes[i] * (0.019 + 0.010))


def test_limit_sides(planar):
    geo = arm_geometry(planar, planar.pose(j1=-2.5, j2=2.5, j3=0.1))
    assert geo.limit_sides == (LimitSide.LOWER, LimitSide.UPPER, LimitSide.NONE)


def test_revolute_arc_spans_the_limits_and_needle_follows_the_child(planar):
    geo = arm_geometry(planar, planar.pose(j2=0.7))
    i = planar.index("j2")
    child_dir = geo.positions[2] - geo.positions[1]
    np.testing.assert_allclose(geo.zero_dirs[i], child_dir / np.linalg.norm(child_dir))
    arc = geo.revolute_arc(i, radius=0.02)
    np.testing.assert_allclose(np.linalg.norm(arc - geo.positions[i], axis=1), 0.02)
    rel = arc - geo.positions[i]
    angles = np.arctan2(rel[:, 1], rel[:, 0])  # j1 at 0, so the world angle is j2's value
    assert angles[0] == pytest.approx(-2.5) and angles[-1] == pytest.approx(2.5)


def test_yaw_joint_under_a_vertical_link_uses_its_frame_for_the_needle(omx):
    geo = arm_geometry(omx, omx.pose(joint1=0.5))
    needle = geo.zero_dirs[omx.index("joint1")]
    np.testing.assert_allclose(needle, [math.cos(0.5), math.sin(0.5), 0], atol=1e-12)


def test_planar_normal_and_default_camera(planar, omx):
    np.testing.assert_allclose(planar_normal(planar), [0, 0, 1])
    assert planar_normal(omx) is None
    cam = default_camera(planar, 640, 480)
    assert cam.elevation == pytest.approx(math.pi / 2)  # looking down the z axes
    assert default_camera(omx, 640, 480).azimuth == pytest.approx(ViewPreset.ISO.angles[0])
    assert default_camera(omx, 640, 480, ViewPreset.SIDE).azimuth == pytest.approx(math.pi / 2)


def test_planar_arm_in_the_xz_plane_opens_as_the_front_view():
    tree = JointTree(
        [Joint("a", None, JointKind.REVOLUTE, (0, 1, 0)),
         Joint("b", "a", JointKind.REVOLUTE, (0, -1, 0), (0, 0, 0.1))],
        [Effector("tip", "b", (0, 0, 0.1))],
    )
    cam = default_camera(tree, 640, 480)
    assert (cam.azimuth, cam.elevation) == pytest.approx((0.0, 0.0))
