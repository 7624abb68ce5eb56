"""``robopose edit``: headless frames and screenshots, save paths, errors."""

import sys
from pathlib import Path

import pygame

from robopose.cli.edit import BUNDLED, no_display, save_path
from robopose.cli.main import main

ROOT = Path(__file__).resolve().parents[2]


def test_headless_screenshot_of_the_bundled_arm(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shot = tmp_path / "edit.png"
    assert main(["edit", "--frames", "2", "--screenshot", str(shot), "--size", "800x500"]) == 0
    assert pygame.image.load(str(shot)).get_size() == (800, 500)
    assert "after 2 frames" in capsys.readouterr().out


def test_planar_config_and_view(tmp_path):
    shot = tmp_path / "p.png"
    config = ROOT / "configs" / "planar_branching.yaml"
    assert main(["edit", str(config), "--frames", "1", "--screenshot", str(shot),
                 "--view", "front"]) == 0
    assert shot.exists()


def test_save_path_never_overwrites_the_bundled_arm_or_a_urdf(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert save_path(None, None) == tmp_path / BUNDLED.name
    assert save_path(Path("arm.urdf"), None) == tmp_path / "arm.yaml"
    assert save_path(Path("a/arm.yaml"), None) == Path("a/arm.yaml")
    assert save_path(Path("arm.yaml"), Path("b.yaml")) == Path("b.yaml")


def test_bad_arguments_are_clean_errors(capsys):
    assert main(["edit", "--frames", "0"]) == 2
    assert main(["edit", "--frames", "1", "--size", "100x100"]) == 2
    assert "at least 640x400" in capsys.readouterr().err
    assert main(["edit", "missing.yaml", "--frames", "1"]) == 2


def test_the_bundled_arm_ships_inside_the_package_and_matches_configs():
    import robopose

    package = Path(robopose.__file__).resolve().parent
    assert BUNDLED.is_relative_to(package)  # configs/ is not installed; the package is
    assert BUNDLED.read_text() == (ROOT / "configs" / "openmanipulator_x.yaml").read_text()


def test_without_a_display_a_windowed_run_is_refused(monkeypatch, capsys):
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    assert main(["edit"]) == 2
    assert main(["edit", "--frames", "1", "--window"]) == 2
    assert "no display to open the window on" in capsys.readouterr().err
    monkeypatch.setenv("DISPLAY", ":99")
    assert not no_display()


def test_play_without_an_animation_is_refused(capsys):
    assert main(["edit", "--play", "--frames", "1"]) == 2
    assert "--play needs --animation FILE" in capsys.readouterr().err
