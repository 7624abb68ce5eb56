"""The solver's float-only forward kinematics agrees with the model's numpy version."""

import numpy as np
import pytest

from robopose.model import effector_positions, joint_frames
from robopose.solver.kernel import kernel_for


@pytest.mark.parametrize("name", ["planar3", "omx", "figure", "scara", "skew"])
def test_frames_match_model(arms, draw, name):
    tree = arms[name]
    kernel = kernel_for(tree)
    for seed in range(20):
        q = draw(tree, seed)
        rots, pos, axes = kernel.frames(list(q))
        frames = joint_frames(tree, q)
        np.testing.assert_allclose(np.array(rots).reshape(-1, 3, 3), frames[:, :3, :3], atol=1e-12)
        np.testing.assert_allclose(np.array(pos), frames[:, :3, 3], atol=1e-12)
        world_axes = np.einsum("nij,nj->ni", frames[:, :3, :3], tree.axes)
        movable = [i for i, j in enumerate(tree.joints) if j.movable]
        np.testing.assert_allclose(np.array(axes)[movable], world_axes[movable], atol=1e-12)
        points = [kernel.effector(rots, pos, e) for e in range(len(tree.effectors))]
        np.testing.assert_allclose(np.array(points), effector_positions(tree, frames), atol=1e-12)


def test_kernel_is_cached_per_tree(arms):
    tree = arms["omx"]
    assert kernel_for(tree) is kernel_for(tree)
    assert kernel_for(arms["scara"]) is not kernel_for(tree)


def test_chain_reach_bounds_every_pose(arms, draw):
    tree = arms["skew"]
    kernel = kernel_for(tree)
    for seed in range(50):
        rots, pos, _ = kernel.frames(list(draw(tree, seed)))
        for e in range(len(tree.effectors)):
            assert np.linalg.norm(kernel.effector(rots, pos, e)) <= kernel.chain_reach[e] + 1e-12


def test_axis_aligned_joints_in_every_direction():
    """The two-column shortcut for ±x, ±y, ±z axes matches the general frames."""
    from robopose.model import Effector, Joint, JointTree

    axes = [(1, 0, 0), (0, -1, 0), (0, 0, -1), (-1, 0, 0), (0, 1, 0), (0, 0, 1)]
    joints = [Joint("j0", None, axis=axes[0], origin_xyz=(0.1, 0.2, 0.3))]
    for i, axis in enumerate(axes[1:], start=1):
        rpy = (0.3, 0.0, 0.0) if i == 3 else (0.0, 0.0, 0.0)  # one tilted joint takes the general path
        joints.append(Joint(f"j{i}", f"j{i - 1}", axis=axis, origin_xyz=(0.1, -0.05, 0.02), origin_rpy=rpy))
    tree = JointTree(joints, [Effector("tip", "j5", (0.05, 0.01, 0.02))])
    kernel = kernel_for(tree)
    assert [a is not None for a in kernel.axial] == [True, True, True, False, True, True]
    q = np.linspace(-2.0, 2.5, len(joints))
    rots, pos, _ = kernel.frames(list(q))
    frames = joint_frames(tree, q)
    np.testing.assert_allclose(np.array(rots).reshape(-1, 3, 3), frames[:, :3, :3], atol=1e-12)
    np.testing.assert_allclose(np.array(pos), frames[:, :3, 3], atol=1e-12)
