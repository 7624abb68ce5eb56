import re

import numpy as np
import pytest

from robopose.errors import ModelError
from robopose.model import Arm
from robopose.motion import Animation, Interpolation, Keyframe, Loop, PartialPose, Quantity, Timeline, check
from tests.helpers import planar_chain
from tests.motion.support import TREE, capped_arm

It = Interpolation


def move(delta: float, seconds: float, interpolation=It.EASE, joint="elbow") -> Timeline:
    a = PartialPose(TREE, TREE.zero_pose().as_dict())
    b = PartialPose(TREE, {joint: delta})
    return Timeline(TREE, [Keyframe(0.0, a, interpolation), Keyframe(seconds, b)])


def test_a_gentle_motion_fits():
    report = check(capped_arm(), move(0.5, 2.0))
    assert report.ok and "ok" in report.format()
    elbow = report.joints[TREE.index("elbow")]
    # an eased move peaks at 1.5·Δ/T and 6·Δ/T² (the smoothstep's maxima)
    assert elbow.peak_velocity == pytest.approx(0.375, rel=1e-3)
    assert elbow.peak_acceleration == pytest.approx(0.75, rel=0.03)
    assert elbow.velocity_time == pytest.approx(1.0, abs=0.01)


def test_velocity_excess_names_joint_time_and_amount():
    report = check(capped_arm(velocity=2.0, acceleration=None), move(2.0, 1.0))
    assert not report.ok
    (excess,) = report.excesses
    assert excess.joint == "elbow" and excess.quantity is Quantity.VELOCITY
    assert excess.time == pytest.approx(0.5, abs=0.01)
    assert abs(excess.value) == pytest.approx(3.0, rel=1e-3) and excess.amount == pytest.approx(1.0, rel=1e-2)
    assert excess.start < 0.5 < excess.end
    text = report.format()
    assert re.search(r"elbow: velocity 3 rad/s at 0\.(495|505) s exceeds the cap 2 rad/s by 1 \(1\.50×", text)


def test_acceleration_excess_and_the_linear_kink():
    report = check(capped_arm(velocity=10.0, acceleration=8.0), move(0.5, 1.0, It.LINEAR), rate_hz=100)
    kinds = {(e.quantity, round(e.time, 2)) for e in report.excesses}
    # constant velocity 0.5 rad/s starts and stops abruptly: ≈ 0.5·100 rad/s² at both ends
    assert kinds == {(Quantity.ACCELERATION, 0.0), (Quantity.ACCELERATION, 1.0)}
    assert all(abs(e.value) == pytest.approx(50, rel=0.05) for e in report.excesses)


def test_position_outside_limits_is_reported():
    report = check(capped_arm(velocity=100, acceleration=None), move(3.0, 10.0))  # elbow limit 2.5
    (excess,) = report.excesses
    assert excess.quantity is Quantity.POSITION and excess.limit == 2.5
    assert excess.value == pytest.approx(3.0) and excess.amount == pytest.approx(0.5)
    assert "above upper limit" in excess.describe()


def test_joints_without_servos_are_not_capped():
    report = check(Arm("bare", TREE), move(2.0, 0.1))
    assert report.ok and report.joints[1].velocity_cap is None


def test_seam_and_unset_joint_warnings_do_not_fail():
    anim = Animation("a.yaml", Timeline(TREE, [Keyframe(0.0, PartialPose(TREE, {"elbow": 0.0})),
                                               Keyframe(2.0, PartialPose(TREE, {"elbow": 0.2}))]), Loop(2))
    report = check(capped_arm(), anim)
    assert report.ok and len(report.warnings) == 2
    assert "not seamless" in report.warnings[0] and "shoulder, lift, wrist" in report.warnings[1]


def test_the_arm_must_match_the_animation():
    with pytest.raises(ModelError, match="are not the arm's"):
        check(Arm("other", planar_chain()), move(0.1, 1.0))


def test_peaks_shrink_with_the_duration():
    arm = capped_arm()
    slow = check(arm, move(1.0, 4.0, It.SMOOTH)).joints[1]
    fast = check(arm, move(1.0, 2.0, It.SMOOTH)).joints[1]
    assert fast.peak_velocity == pytest.approx(2 * slow.peak_velocity, rel=1e-3)
    assert fast.peak_acceleration == pytest.approx(4 * slow.peak_acceleration, rel=0.05)
    assert np.isfinite(slow.peak_acceleration)
