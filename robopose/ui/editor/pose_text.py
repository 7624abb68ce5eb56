"""A pose as text, for the clipboard: the YAML flow mapping a config's ``poses:`` section holds,
so a pose copied in the editor pastes into a config file, and one copied from a file (or from
another editor) pastes onto the arm.

Angles are in radians and lengths in metres, as in the files. No pygame, no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from robopose.config.bounded_yaml import load_yaml
from robopose.errors import ConfigError
from robopose.model import JointTree, Pose

MAX_PASTE_CHARS = 100_000  # a pasted pose is a line or a few; a clipboard holding a book is not one


def format_pose(tree: JointTree, pose: Pose) -> str:
    """``pose``'s independent joints as a one-line YAML flow mapping (followers are derived,
    so they are left out), each value to 6 significant digits: ``{joint1: 0.1, joint2: -0.5}``."""
    q = pose.as_dict()
    return "{" + ", ".join(f"{name}: {q[name]:.6g}" for name in tree.independent) + "}"


def parse_pose(text: str, tree: JointTree, base: Pose) -> tuple[Pose, str]:
    """The pose ``text`` describes over ``base`` (joints it leaves out keep their values),
    clipped to the limits, and a note on what was done (joints clipped, followers set through
    their leaders). ``text`` is a mapping of joint names to numbers, or one named pose
    (``home: {joint1: 0.1}``) as a config's ``poses:`` lists them. Raises
    :class:`~robopose.errors.ConfigError` saying what is wrong with it."""
    if len(text) > MAX_PASTE_CHARS:
        raise ConfigError(f"it holds {len(text)} characters, not a pose", file="clipboard")
    data = load_yaml(text, "clipboard")
    values = _values(data)
    unknown = [name for name in values if name not in tree]
    if unknown:
        raise ConfigError(f"no joint {', '.join(map(repr, unknown))} in this arm (joints: "
                          f"{', '.join(tree.names)})", file="clipboard")
    numbers: dict[str, float] = {}
    for name, value in values.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not math.isfinite(float(value)):
            raise ConfigError(f"joint {name!r}: expected a finite number, got {value!r}",
                              file="clipboard", key=name)
        numbers[name] = float(value)
    followers = [n for n in numbers if n in tree.followers]
    for name in followers:  # a follower stands for its leader, unless the leader is given too
        leader = tree.leader_of(name)
        value = numbers.pop(name)
        if leader is not None and leader not in numbers:
            numbers[leader] = tree.leader_value(name, value)
    wanted = base.replace(numbers)
    pose = wanted.clip(tree)
    notes = [f"{len(numbers)} joint(s)"]
    clipped = [n for n in numbers if pose[n] != wanted[n]]
    if clipped:
        notes.append(f"clipped to the limits: {', '.join(clipped)}")
    if followers:
        notes.append(f"set through their leaders: {', '.join(followers)}")
    return pose, "; ".join(notes)


def _values(data: object) -> Mapping[str, object]:
    if not isinstance(data, dict) or not data:
        raise ConfigError("the clipboard holds no pose: expected a mapping of joint names to "
                          "values, e.g. {joint1: 0.1, joint2: -0.5}", file="clipboard")
    if len(data) == 1:
        inner = next(iter(data.values()))
        if isinstance(inner, dict):  # one named pose, as a config lists them
            data = inner
    if not all(isinstance(k, str) for k in data):
        raise ConfigError("the clipboard's pose has a key that is not a joint name",
                          file="clipboard")
    return data
