import math

import pytest

from robopose.errors import ModelError
from robopose.motion import Animation, Keyframe, Loop, PartialPose, Timeline
from tests.motion.support import TREE


def timeline(last: float) -> Timeline:
    a = PartialPose(TREE, TREE.pose(elbow=0.0).as_dict())
    b = PartialPose(TREE, TREE.pose(elbow=last).as_dict())
    return Timeline(TREE, [Keyframe(0.0, a), Keyframe(1.0, PartialPose(TREE, {"elbow": 1.0})),
                           Keyframe(2.0, b)])


def test_loop_settings():
    assert not Loop().repeats and Loop(3).repeats and Loop.infinite().repeats
    with pytest.raises(ModelError, match="integer ≥ 1"):
        Loop(0)


def test_playback_time_wraps_for_every_pass_then_holds_the_end():
    anim = Animation("arm.yaml", timeline(0.0), Loop(2))
    assert anim.duration == 2.0 and anim.playback_duration == 4.0
    assert anim.playback_time(2.5) == pytest.approx(0.5)
    assert anim.playback_time(9.0) == 2.0 and anim.playback_time(-1.0) == 0.0
    forever = anim.with_loop(Loop.infinite())
    assert forever.playback_duration == math.inf and forever.playback_time(101.0) == pytest.approx(1.0)


def test_seam_warning_only_when_a_repeating_loop_jumps():
    assert Animation("arm.yaml", timeline(0.5), Loop(1)).seam_warning() is None
    assert Animation("arm.yaml", timeline(0.0), Loop(3)).seam_warning() is None
    message = Animation("arm.yaml", timeline(0.5), Loop.infinite()).seam_warning()
    assert message and "elbow (0.5)" in message and "not seamless" in message


def test_sample_and_arm_path():
    anim = Animation("../configs/arm.yaml", timeline(0.0), source="/x/anims/a.yaml")
    assert anim.sample(1.0)["elbow"] == 1.0 and anim.first_pose["elbow"] == 0.0
    assert str(anim.resolved_arm_path) == "/x/anims/../configs/arm.yaml"
    assert anim == Animation("../configs/arm.yaml", timeline(0.0))  # source is not compared
