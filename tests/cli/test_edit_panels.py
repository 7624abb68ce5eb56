"""``robopose edit`` with the timeline and hardware panels: an animation, the simulated bus."""

from pathlib import Path

import pygame
import pytest

from robopose.cli.edit_panels import SimPorts
from robopose.cli.main import main
from robopose.errors import RoboposeError

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def settings_in_tmp(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.chdir(tmp_path)


def test_animation_playing_live_on_the_simulated_bus(tmp_path, capsys):
    shot = tmp_path / "live.png"
    assert main(["edit", "--animation", str(ROOT / "examples" / "omx_wave.yaml"), "--play",
                 "--live", "--frames", "5", "--screenshot", str(shot)]) == 0
    assert pygame.image.load(str(shot)).get_size() == (1280, 800)
    assert "after 5 frames" in capsys.readouterr().out


def test_an_animation_that_does_not_open_is_an_error(tmp_path):
    with pytest.raises(RoboposeError, match="open failed"):
        from robopose.cli.edit import run
        from robopose.cli.main import build_parser

        run(build_parser().parse_args(["edit", "--animation", str(tmp_path / "none.yaml"),
                                       "--frames", "1"]))


def test_sim_ports_lease_a_bus_and_give_it_back():
    import robopose.sim as sim
    from robopose.config import load_arm

    arm = load_arm(ROOT / "configs" / "openmanipulator_x.yaml")
    lease = SimPorts(arm)("sim://")
    name = lease.url.removeprefix("sim://")
    assert sim.lookup(name).ids == (11, 12, 13, 14, 15)
    lease.release()
    assert name not in sim.registry.names()
    assert SimPorts(arm)("/dev/ttyUSB0").url == "/dev/ttyUSB0"
