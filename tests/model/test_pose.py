import numpy as np
import pytest

from robopose.errors import ModelError, UnknownNameError
from robopose.model import Pose


def test_pose_is_read_only_and_keyed_by_name():
    pose = Pose(("a", "b"), [1.0, 2.0])
    assert pose["b"] == 2.0
    assert dict(pose) == {"a": 1.0, "b": 2.0}
    with pytest.raises(ValueError):
        pose.q[0] = 5.0
    with pytest.raises(UnknownNameError, match="unknown joint 'c'; known: a, b"):
        pose["c"]


def test_replace_returns_a_new_pose():
    pose = Pose(("a", "b"), [1.0, 2.0])
    other = pose.replace({"a": 3.0}, b=4.0)
    assert other.as_dict() == {"a": 3.0, "b": 4.0}
    assert pose.as_dict() == {"a": 1.0, "b": 2.0}
    with pytest.raises(UnknownNameError):
        pose.replace(z=1.0)


def test_equality_and_hash():
    assert Pose(("a",), [1.0]) == Pose(("a",), np.array([1.0]))
    assert Pose(("a",), [1.0]) != Pose(("a",), [1.5])
    assert len({Pose(("a",), [1.0]), Pose(("a",), [1.0])}) == 1


def test_bad_values_are_refused():
    with pytest.raises(ModelError, match="2 values for 3 joints"):
        Pose(("a", "b", "c"), [1.0, 2.0])
    with pytest.raises(ModelError, match="not finite: b"):
        Pose(("a", "b"), [1.0, float("nan")])
