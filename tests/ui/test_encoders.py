"""GIF and MP4 encoders: one image per frame, clear errors when the library is missing."""

import sys

import pygame
import pytest

from robopose.errors import RoboposeError
from robopose.ui.draw.encoders import GifWriter, Mp4Writer


def frames(count, size=(64, 48)):
    out = []
    for k in range(count):
        s = pygame.Surface(size)
        s.fill((20 * k % 255, 40, 90))
        out.append(s)
    return out


def test_gif_frames_and_duration(tmp_path):
    pil = pytest.importorskip("PIL.Image")
    writer = GifWriter(tmp_path / "a.gif", fps=10)
    for s in frames(4):
        writer.add(s)
    writer.close()
    with pil.open(tmp_path / "a.gif") as img:
        assert img.n_frames == 4 and img.info["duration"] == 100


def test_gif_without_frames_writes_nothing(tmp_path):
    pytest.importorskip("PIL")
    GifWriter(tmp_path / "b.gif", fps=10).close()
    assert not (tmp_path / "b.gif").exists()


def test_mp4_frame_count(tmp_path):
    ffmpeg = pytest.importorskip("imageio_ffmpeg")
    writer = Mp4Writer(tmp_path / "a.mp4", fps=10, size=(64, 48))
    for s in frames(12):
        writer.add(s)
    writer.close()
    count, seconds = ffmpeg.count_frames_and_secs(str(tmp_path / "a.mp4"))
    assert count == 12 and seconds == pytest.approx(1.2, abs=0.05)


def test_mp4_checks_sizes(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    with pytest.raises(RoboposeError, match="even frame size"):
        Mp4Writer(tmp_path / "odd.mp4", fps=10, size=(63, 48))
    writer = Mp4Writer(tmp_path / "c.mp4", fps=10, size=(64, 48))
    with pytest.raises(RoboposeError, match="differs"):
        writer.add(pygame.Surface((32, 32)))
    writer.close()
    assert not (tmp_path / "c.mp4").exists()


def test_missing_libraries_name_the_extra(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "PIL", None)
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(RoboposeError, match=r"robopose\[media\]"):
        GifWriter(tmp_path / "x.gif", 10)
    with pytest.raises(RoboposeError, match=r"robopose\[video\]"):
        Mp4Writer(tmp_path / "x.mp4", 10, (64, 48))
