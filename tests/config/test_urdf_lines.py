"""URDF refusals point at the element at fault (not its joint) and name the attribute."""

import pytest

from robopose.config import parse_urdf
from robopose.errors import ConfigError

# Each element on its own line, so the joint's line (7) and each child's line differ.
ROBOT = """<?xml version="1.0"?>
<robot name="lines">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="fore"/>
    <child link="tip"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.05"/>
  </joint>
</robot>
"""


def _refusal(old: str, new: str) -> str:
    assert ROBOT.count(old) == 1, old
    with pytest.raises(ConfigError) as info:
        parse_urdf(ROBOT.replace(old, new), "configs/x.urdf")
    return str(info.value)


@pytest.mark.parametrize(("old", "new", "message"), [
    ('upper="2"', 'upper="abc"',
     "configs/x.urdf:19: joint 'elbow' <limit upper=\"abc\">: upper must be a number"),
    ('lower="-2"', 'lower="nan"',
     "configs/x.urdf:19: joint 'elbow' <limit lower=\"nan\">: lower must be a finite number"),
    ('lower="-2"', 'lower="3"',
     "configs/x.urdf:19: joint 'elbow' <limit lower=\"3\">: lower 3 is above upper 2"),
    ('lower="-2" upper="2"', 'upper="2"',
     "configs/x.urdf:19: joint 'elbow': <limit> needs the attribute 'lower'"),
    ('upper="0.05"', 'upper="5000"',
     "configs/x.urdf:26: joint 'slide' <limit upper=\"5000\">: upper must be a finite number "
     "within ±1000"),
    ('<origin xyz="0 0 0.2" rpy="0 0 0"/>', '<origin xyz="0 0 0.2" rpy="0 x 0"/>',
     "configs/x.urdf:17: joint 'elbow' <origin rpy=\"0 x 0\">: rpy must be 3 numbers"),
    ('<origin xyz="0 0 0.2" rpy="0 0 0"/>', '<origin xyz="0 0.2" rpy="0 0 0"/>',
     "configs/x.urdf:17: joint 'elbow' <origin xyz=\"0 0.2\">: xyz must be 3 numbers, got 2"),
    ('<origin xyz="0.1 0 0"/>', '<origin xyz="0.1 0 1e9"/>',
     "configs/x.urdf:24: joint 'slide' <origin xyz=\"0.1 0 1e9\">: xyz must be finite numbers "
     "within ±1000"),
    ('<axis xyz="1 0 0"/>', '<axis xyz="0 0 0"/>',
     "configs/x.urdf:25: joint 'slide' <axis xyz=\"0 0 0\">: xyz must not be the zero vector"),
    ('<axis xyz="1 0 0"/>', '<axis xyz="1 0 inf"/>',
     "configs/x.urdf:25: joint 'slide' <axis xyz=\"1 0 inf\">: xyz must be finite numbers"),
    ('<child link="fore"/>', '<child link="forearm"/>',
     "configs/x.urdf:16: joint 'elbow' <child link=\"forearm\">: unknown link 'forearm'"),
    ('<parent link="upper"/>', '<parent/>',
     "configs/x.urdf:15: joint 'elbow': <parent> needs a link=\"...\" attribute"),
])
def test_each_refusal_is_at_the_elements_own_line_and_names_the_attribute(old, new, message):
    text = _refusal(old, new)
    assert text.startswith(message), text
    assert "\n" not in text


def test_a_missing_element_is_reported_at_its_joint():
    text = _refusal('    <limit lower="0" upper="0.05"/>\n', "")
    assert text.startswith("configs/x.urdf:21: joint 'slide': a prismatic joint needs <limit")


def test_a_long_attribute_value_is_cut_short():
    text = _refusal('upper="2"', 'upper="' + "9" * 5000 + 'x"')
    assert len(text) < 200
    assert text.startswith("configs/x.urdf:19: joint 'elbow' <limit upper=\"9999")
