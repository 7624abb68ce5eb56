"""``robopose edit``: headless frames and screenshots, save paths, errors."""

import sys
from pathlib import Path

import pygame
import pytest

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
    assert "--play needs an animation (CONFIG ANIMATION or --animation FILE)" in capsys.readouterr().err


def _opened(monkeypatch):
    """Replace the editor loop by one that records the state it was given."""
    import robopose.ui.app as app

    seen = {}

    def fake_run(state, **kwargs):
        seen["state"] = state
        return app.RunResult(state, 1, [0.0])

    monkeypatch.setattr(app, "run", fake_run)
    return seen


def test_edit_config_animation_opens_both(monkeypatch):
    seen = _opened(monkeypatch)
    config, wave = ROOT / "configs" / "openmanipulator_x.yaml", ROOT / "examples" / "omx_wave.yaml"
    assert main(["edit", str(config), str(wave), "--frames", "1"]) == 0
    state = seen["state"]
    assert state.timeline.path == wave and state.doc.arm.source == config


def test_edit_an_animation_alone_opens_it_with_the_arm_it_names(monkeypatch):
    seen = _opened(monkeypatch)
    wave = ROOT / "examples" / "omx_wave.yaml"
    assert main(["edit", str(wave), "--frames", "1"]) == 0
    state = seen["state"]
    assert state.timeline.path == wave
    assert state.doc.arm.source.resolve() == (ROOT / "configs" / "openmanipulator_x.yaml")
    assert state.path.resolve() == ROOT / "configs" / "openmanipulator_x.yaml"  # Ctrl+S: the arm


def test_edit_with_the_files_swapped_says_how_to_call_it(capsys):
    wave, config = ROOT / "examples" / "omx_wave.yaml", ROOT / "configs" / "openmanipulator_x.yaml"
    assert main(["edit", str(wave), str(config), "--frames", "1"]) == 2
    assert "robopose edit takes the arm config first, then the animation" in capsys.readouterr().err


def test_edit_refuses_the_animation_given_twice(capsys):
    wave = str(ROOT / "examples" / "omx_wave.yaml")
    assert main(["edit", str(ROOT / "configs" / "openmanipulator_x.yaml"), wave,
                 "--animation", wave, "--frames", "1"]) == 2
    assert "give the animation once" in capsys.readouterr().err


@pytest.mark.parametrize("flag", ["--connect", "--live"])
@pytest.mark.parametrize("frames", ["1", "5"])
def test_connect_to_a_port_that_cannot_be_opened_exits_1_with_one_line(flag, frames, tmp_path,
                                                                        capsys):
    missing = tmp_path / "no-such-adapter"
    code = main(["edit", str(ROOT / "configs" / "openmanipulator_x.yaml"), flag, "--port",
                 str(missing), "--frames", frames])
    err = capsys.readouterr().err
    assert code == 1
    assert err.startswith(f"robopose edit: could not open {missing}") and "No such file" in err
    assert len(err.strip().splitlines()) == 1


def test_connect_to_the_simulated_bus_still_exits_0(capsys):
    assert main(["edit", str(ROOT / "configs" / "openmanipulator_x.yaml"), "--connect",
                 "--frames", "2"]) == 0
