"""Headless rendering of a motion to PNG frames and a GIF."""

import itertools
import math

import numpy as np
import pygame
import pytest

from robopose.errors import RoboposeError
from robopose.ui.draw.render import (
    RenderSettings,
    frame_times,
    iter_frames,
    parse_size,
    render_frames,
)


def wave(tree):
    """A test motion: j1 and j2 swing sinusoidally over 1 s."""

    def sample(t: float):
        return tree.pose(j1=0.8 * math.sin(2 * math.pi * t), j2=0.5 * t)

    return sample


def test_frame_times():
    np.testing.assert_allclose(frame_times(1.0, 4), [0, 0.25, 0.5, 0.75, 1.0])
    assert len(frame_times(0.99, 10)) == 10
    assert len(frame_times(0.0, 30)) == 1


def test_frame_times_are_counted_before_any_array_is_made():
    from robopose.errors import ModelError

    for duration, fps in ((1e7, 1e9), (10.0, float("inf")), (10.0, float("nan")), (10.0, 0.0)):
        with pytest.raises(ModelError, match="rendered frames"):
            frame_times(duration, fps)
    with pytest.raises(RoboposeError):
        frame_times(float("nan"), 30)


def test_parse_size():
    assert parse_size("640x360") == (640, 360)
    with pytest.raises(RoboposeError, match="1280x720"):
        parse_size("640*360")


def test_settings_are_checked():
    with pytest.raises(RoboposeError):
        RenderSettings(fps=0)
    with pytest.raises(RoboposeError):
        RenderSettings(width=4)


def test_render_frames_writes_numbered_pngs_of_the_right_size(planar, tmp_path):
    settings = RenderSettings(fps=10, width=160, height=90)
    calls = []
    paths = render_frames(planar, wave(planar), 1.0, tmp_path / "out", settings,
                          progress=lambda d, n: calls.append((d, n)))
    assert [p.name for p in paths] == [f"frame_{k:05d}.png" for k in range(11)]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [p.name for p in paths]
    assert calls[-1] == (11, 11) and len(calls) == 11
    images = [pygame.image.load(str(p)) for p in paths]
    assert all(img.get_size() == (160, 90) for img in images)
    arrays = [pygame.surfarray.array3d(img) for img in images]
    for a, b in itertools.pairwise(arrays):
        assert not np.array_equal(a, b)


def test_camera_is_framed_once_for_the_whole_motion(planar):
    settings = RenderSettings(fps=4, width=120, height=80)
    frames = [pygame.surfarray.array3d(s) for _, s in iter_frames(planar, wave(planar), 1.0,
                                                                  settings)]
    still = [pygame.surfarray.array3d(s) for _, s in
             iter_frames(planar, lambda t: planar.zero_pose(), 1.0, settings)]
    assert len(frames) == 5
    assert all(np.array_equal(still[0], s) for s in still)


def test_gif_has_one_image_per_frame(planar, tmp_path):
    pil = pytest.importorskip("PIL.Image")
    gif = tmp_path / "wave.gif"
    settings = RenderSettings(fps=5, width=96, height=64)
    render_frames(planar, wave(planar), 1.0, tmp_path / "frames", settings, gif=gif)
    with pil.open(gif) as img:
        assert img.n_frames == 6
        assert img.size == (96, 64)


def test_gif_without_pillow_is_a_clear_error_before_any_frame(planar, tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "PIL", None)  # makes "from PIL import Image" fail
    with pytest.raises(RoboposeError, match=r"robopose\[media\]"):
        render_frames(planar, wave(planar), 1.0, tmp_path / "f", RenderSettings(fps=2),
                      gif=tmp_path / "x.gif")
    assert not any((tmp_path / "f").iterdir())
