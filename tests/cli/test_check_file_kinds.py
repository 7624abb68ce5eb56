"""An animation given where an arm config goes, or an arm config where an animation goes: every
command that takes one says which file it got and how to call it, with exit 2."""

import os

import pytest

from robopose.cli.main import main
from tests.helpers import CONFIGS, ROOT

EXAMPLES = ROOT / "examples"

OMX = str(CONFIGS / "openmanipulator_x.yaml")
WAVE = str(EXAMPLES / "omx_wave.yaml")
ITS_ARM = os.path.normpath(EXAMPLES / "../configs/openmanipulator_x.yaml")


def test_check_given_an_animation_names_it_and_the_call_that_works(capsys):
    assert main(["check", WAVE]) == 2
    err = capsys.readouterr().err
    assert "unknown key" not in err
    assert "this is an animation, not an arm config" in err
    assert f"robopose check {ITS_ARM} {WAVE}" in err
    assert len(err.strip().splitlines()) == 1


# Commands whose first argument is an arm config, with the other arguments they need.
CONFIG_FIRST = [
    ["check"], ["ik", "--target", "0.2,0,0.1"], ["sim", "--virtual"], ["move", "home"],
    ["collisions"], ["capture", "--once"],
    ["play", WAVE, "--dry-run"], ["export", WAVE, "--out", "x.csv"],
    ["render", WAVE, "--out", "frames"],
]


@pytest.mark.parametrize("command", CONFIG_FIRST, ids=lambda c: c[0])
def test_every_command_given_an_animation_for_its_config_says_so(command, capsys, tmp_path,
                                                                  monkeypatch):
    monkeypatch.chdir(tmp_path)
    name, *rest = command
    assert main([name, WAVE, *rest]) == 2
    err = capsys.readouterr().err
    assert f"robopose {name}: {WAVE}:" in err
    assert "this is an animation, not an arm config" in err and ITS_ARM in err
    if name in ("play", "export", "render", "check"):
        assert f"robopose {name} {ITS_ARM} {WAVE}" in err  # the arguments the right way round
    else:
        assert f"robopose {name} takes an arm config, not an animation" in err


@pytest.mark.parametrize("name", ["check", "play", "export", "render"])
def test_an_arm_config_given_as_the_animation_says_how_to_call_it(name, capsys, tmp_path,
                                                                   monkeypatch):
    monkeypatch.chdir(tmp_path)
    extra = {"play": ["--dry-run"], "export": ["--out", "x.csv"], "render": ["--out", "f"]}
    assert main([name, OMX, OMX, *extra.get(name, [])]) == 2
    err = capsys.readouterr().err
    assert "this is an arm config, not an animation" in err
    assert f"robopose {name} {OMX} ANIMATION" in err


def test_an_animation_without_an_arm_still_says_what_it_is(tmp_path, capsys):
    path = tmp_path / "anim.yaml"
    path.write_text("version: 1\nkeyframes: []\n")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:2: this is an animation" in err and "CONFIG" in err
