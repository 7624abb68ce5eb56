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
