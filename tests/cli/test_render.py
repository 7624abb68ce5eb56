"""``robopose render``: frames on disk, GIF, progress bar, and errors reported without a traceback."""

import io
from pathlib import Path

import pygame
import pytest

from robopose.cli.main import main
from robopose.cli.render import ProgressBar

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "openmanipulator_x.yaml"
WAVE = ROOT / "examples" / "omx_wave.yaml"


def test_renders_every_frame_at_the_requested_size(tmp_path, capsys):
    out = tmp_path / "frames"
    code = main(["render", str(CONFIG), str(WAVE), "--out", str(out), "--fps", "2",
                 "--size", "200x120", "--view", "side", "--keys"])
    assert code == 0
    frames = sorted(out.iterdir())
    from robopose.config.animation_file import load_animation

    duration = load_animation(WAVE).duration
    assert len(frames) == int(duration * 2 + 1e-9) + 1
    assert frames[0].name == "frame_00000.png"
    assert pygame.image.load(str(frames[-1])).get_size() == (200, 120)
    captured = capsys.readouterr()
    assert f"{len(frames)}/{len(frames)} frames" in captured.err
    assert f"wrote {len(frames)} frames" in captured.out


def test_writes_a_gif(tmp_path):
    pytest.importorskip("PIL")
    gif = tmp_path / "wave.gif"
    assert main(["render", str(CONFIG), str(WAVE), "--out", str(tmp_path / "f"), "--fps", "1",
                 "--size", "64x48", "--gif", str(gif)]) == 0
    assert gif.stat().st_size > 0


def test_bad_size_is_a_clean_error(tmp_path, capsys):
    code = main(["render", str(CONFIG), str(WAVE), "--out", str(tmp_path), "--size", "big"])
    assert code == 2
    assert "1280x720" in capsys.readouterr().err


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_redraws_in_place_and_ends_the_line():
    stream = Terminal()
    bar = ProgressBar(stream, width=10)
    bar(5, 10)
    bar(10, 10)
    text = stream.getvalue()
    assert "\r[#####.....] 5/10 frames" in text
    assert text.endswith("\n") and "[##########] 10/10" in text


def test_progress_bar_off_a_terminal_writes_only_the_last_state():
    stream = io.StringIO()
    bar = ProgressBar(stream, width=10)
    bar(5, 10)
    assert stream.getvalue() == ""
    bar(10, 10)
    assert stream.getvalue().startswith("[##########] 10/10 frames") and "\r" not in stream.getvalue()


def test_writes_an_mp4(tmp_path, capsys):
    ffmpeg = pytest.importorskip("imageio_ffmpeg")
    video = tmp_path / "wave.mp4"
    assert main(["render", str(CONFIG), str(WAVE), "--out", str(tmp_path / "f"), "--fps", "2",
                 "--size", "160x90", "--mp4", str(video)]) == 0
    count, _ = ffmpeg.count_frames_and_secs(str(video))
    assert count == len(list((tmp_path / "f").iterdir()))
    assert str(video) in capsys.readouterr().out
