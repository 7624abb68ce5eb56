import os

import pytest

from robopose.cli.main import main
from robopose.collision.suggest import suggest_allowed
from robopose.config import load_arm
from robopose.model import Effector, Joint, JointTree
from robopose.model.collision_spec import Box, CollisionSpec, KeepOut
from tests.helpers import CONFIGS

OMX = CONFIGS / "openmanipulator_x.yaml"


def test_suggest_appends_an_allowed_block_and_keeps_every_line(tmp_path, capsys):
    config = tmp_path / "arm.yaml"
    original = OMX.read_text().split("  allowed:\n")[0]  # the bundled config as before its suggestions
    config.write_text(original)
    assert main(["collisions", str(config), "--suggest", "--samples", "500"]) == 0
    out = capsys.readouterr().out
    assert "allow: joint3 – gripper: never in contact in 500 random poses" in out
    text = config.read_text()
    assert text.startswith(original.rstrip("\n"))  # the section ends the file: appended
    assert "# Added by robopose collisions --suggest from 500 random poses (seed 0)." in text
    allowed = {p.key: p.reason for p in load_arm(config).collision.allowed}
    assert frozenset(("joint3", "gripper")) in allowed
    # Suggested again, nothing is left to add and the file is unchanged.
    assert main(["collisions", str(config), "--suggest", "--samples", "500"]) == 0
    assert "no pairs to allow" in capsys.readouterr().out and config.read_text() == text


EXISTING = """\
version: 1
name: two
joints:
  - {name: a, axis: [0, 0, 1], xyz: [0, 0, 0.05], limits: [-2, 2]}
  - {name: b, parent: a, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-2, 2]}
  - {name: c, parent: b, axis: [0, 1, 0], xyz: [0, 0, 0.1], limits: [-0.2, 0.2]}
effectors:
  - {name: tip, joint: c, point: [0, 0, 0.1]}
collision:
  radius: 0.01
  allowed:
    # kept: the cable runs there
    - {pair: [a, floor], reason: mine}
  floor: -0.01

poses:
  home: {b: 0.1}
"""


@pytest.mark.parametrize("allowed", ["block", "empty"])
def test_suggest_adds_to_an_existing_list_in_the_middle_of_the_file(tmp_path, allowed):
    text = EXISTING if allowed == "block" else EXISTING.replace(
        "  allowed:\n    # kept: the cable runs there\n    - {pair: [a, floor], reason: mine}\n",
        "  allowed: []\n")
    config = tmp_path / "arm.yaml"
    config.write_text(text)
    assert main(["collisions", str(config), "--suggest", "--samples", "300"]) == 0
    new = config.read_text()
    kept = [line for line in text.splitlines() if "allowed:" not in line]
    assert [line for line in new.splitlines() if line in kept] == kept  # nothing lost or moved
    arm = load_arm(config)
    pairs = {p.key for p in arm.collision.allowed}
    assert frozenset(("base", "b")) in pairs  # b's link sits on a's, 10 cm above the base
    # a turns about its own vertical axis: always as far from the floor (the user's own line is
    # kept where there was one).
    reasons = {p.key: p.reason for p in arm.collision.allowed}
    assert reasons[frozenset(("a", "floor"))] == ("mine" if allowed == "block" else
                                                  "50.0 mm apart in every one of 300 random poses: "
                                                  "no joint moves them")
    assert arm.named_pose("home")["b"] == 0.1 and arm.collision.floor == -0.01


def test_suggest_writes_through_a_symbolic_link(tmp_path):
    target = tmp_path / "real.yaml"
    target.write_text(OMX.read_text())
    link = tmp_path / "link.yaml"
    os.symlink(target, link)
    assert main(["collisions", str(link), "--suggest", "--samples", "200"]) == 0
    assert link.is_symlink() and "allowed:" in target.read_text()


def test_without_a_section_the_command_says_so(tmp_path, capsys):
    config = tmp_path / "arm.yaml"
    config.write_text(EXISTING[:EXISTING.index("collision:")])
    assert main(["collisions", str(config), "--suggest"]) == 2
    assert "no collision: section" in capsys.readouterr().err


def test_listing_without_suggest_changes_nothing(capsys):
    before = OMX.read_text()
    assert main(["collisions", str(OMX)]) == 0
    out = capsys.readouterr().out
    assert "16 pairs checked, 5 allowed" in out and "checked: joint2 – floor" in out
    assert "allowed: joint1 – floor (5.0 mm apart" in out
    assert OMX.read_text() == before


def test_suggestions_always_home_and_never_but_not_never_for_the_world():
    tree = JointTree([
        Joint("a", None, "revolute", (0, 0, 1), (0, 0, 0.05)),
        Joint("b", "a", "revolute", (0, 0, 1), (0.01, 0, 0.0)),   # beside a's link: always
        Joint("c", "a", "revolute", (0, 1, 0), (0, 0, 0.3), lower=-0.1, upper=0.1),
        Joint("d", "c", "revolute", (0, 1, 0), (0, 0, 0.2), lower=-3.14, upper=3.14),
    ], [Effector("tip", "d", (0, 0, 0.25))])
    spec = CollisionSpec(radius=0.01, floor=None,
                         boxes=(KeepOut("far", Box((0.1, 0.1, 0.1), (3, 3, 3))),))
    home = tree.pose(d=3.14)  # d's link folds back down onto a's
    reasons = {p.key: p.reason for p in suggest_allowed(tree, spec, home, samples=400)}
    assert reasons[frozenset(("base", "b"))] == "in contact in all 400 random poses"
    assert reasons[frozenset(("a", "d"))] == "in contact in the home pose"
    # c turns about its own end, nearest b: the two stay as far apart whatever the joints do.
    assert reasons[frozenset(("b", "c"))] == ("280.2 mm apart in every one of 400 random poses: "
                                              "no joint moves them")
    assert not any("far" in key for key in reasons)


def test_a_pair_whose_distance_no_joint_changes_is_suggested_even_against_the_floor():
    # A turret turning about its own axis above the floor: always 30 mm clear of it. A keep-out
    # box is the user's to move, so it stays checked even at a constant distance.
    tree = JointTree([
        Joint("turret", None, "revolute", (0, 0, 1), (0, 0, 0.04)),
        Joint("arm", "turret", "revolute", (0, 1, 0), (0, 0, 0.1)),
    ], [Effector("tip", "arm", (0.2, 0, 0))])
    spec = CollisionSpec(radius=0.01, boxes=(KeepOut("shelf", Box((0.1, 0.1, 0.1), (0, 0, 2))),))
    reasons = {p.key: p.reason for p in suggest_allowed(tree, spec, tree.zero_pose(), samples=300)}
    assert frozenset(("turret", "shelf")) not in reasons
    assert reasons[frozenset(("turret", "floor"))] == (
        "30.0 mm apart in every one of 300 random poses: no joint moves them")
    assert frozenset(("arm", "floor")) not in reasons  # the arm swings down to the floor
