"""Render a motion headless: one picture per frame, as numbered PNG files, optionally a GIF/MP4.

The motion is any ``sample(t) -> Pose`` over ``[0, duration]`` [s], so this module does not
depend on how animations are stored. The camera is framed once over the whole motion, so the
view does not jump between frames.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pygame

from robopose.errors import RoboposeError
from robopose.model import JointTree, Pose
from robopose.motion.bounds import MAX_SAMPLES, sample_count
from robopose.ui.draw.camera import Camera, ViewPreset
from robopose.ui.draw.encoders import FrameWriter, GifWriter, Mp4Writer
from robopose.ui.draw.geometry import Scene, default_camera, reach_points
from robopose.ui.draw.scene import draw_scene
from robopose.ui.draw.style import DEFAULT_OPTIONS, DEFAULT_THEME, DrawOptions, Theme

Sampler = Callable[[float], Pose]
Progress = Callable[[int, int], None]

FRAME_PATTERN = "frame_{:05d}.png"
_FRAMING_SAMPLES = 64  # poses sampled over the motion to frame the camera


@dataclass(frozen=True)
class RenderSettings:
    """How to render: ``fps`` [1/s], ``width``/``height`` [px], ``view`` (None: the arm's default)."""

    fps: float = 30.0
    width: int = 1280
    height: int = 720
    view: ViewPreset | None = None
    theme: Theme = DEFAULT_THEME
    options: DrawOptions = field(default=DEFAULT_OPTIONS)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fps) and self.fps > 0):
            raise RoboposeError(f"fps must be a positive number, got {self.fps!r}")
        if self.width < 16 or self.height < 16:
            raise RoboposeError(f"frame size must be at least 16x16, got {self.width}x{self.height}")


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x720"`` → (1280, 720)."""
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise RoboposeError(f"size must look like 1280x720, got {text!r}") from None


def frame_times(duration: float, fps: float) -> np.ndarray:
    """Times [s] of every frame: 0, 1/fps, ... up to and including ``duration`` when it falls on one."""
    if not (math.isfinite(duration) and duration >= 0):
        raise RoboposeError(f"duration must be a finite number ≥ 0, got {duration!r}")
    # Counted before the array exists: duration × fps comes from the user.
    count = sample_count(duration, fps, MAX_SAMPLES, "rendered frames") + 1
    return np.arange(count) / fps


def framed_camera(
    tree: JointTree, sample: Sampler, duration: float, settings: RenderSettings
) -> Camera:
    """A camera that keeps the whole motion in view."""
    times = np.linspace(0.0, duration, _FRAMING_SAMPLES) if duration > 0 else np.zeros(1)
    points = reach_points(tree, [sample(float(t)) for t in times])
    camera = default_camera(tree, settings.width, settings.height, settings.view)
    return camera.fit(points)


def iter_frames(
    tree: JointTree,
    sample: Sampler,
    duration: float,
    settings: RenderSettings = RenderSettings(),
    camera: Camera | None = None,
    ghosts: tuple[Pose, ...] = (),
) -> Iterator[tuple[float, pygame.Surface]]:
    """Yield (time [s], surface) per frame; the same surface is redrawn each time.

    ``ghosts`` are poses drawn faintly behind the arm in every frame (e.g. the key frames).
    """
    camera = camera or framed_camera(tree, sample, duration, settings)
    surface = pygame.Surface((settings.width, settings.height))
    for t in frame_times(duration, settings.fps):
        scene = Scene(tree, sample(float(t)), ghosts=ghosts)
        draw_scene(surface, camera, scene, settings.theme, settings.options)
        yield float(t), surface


def render_frames(
    tree: JointTree,
    sample: Sampler,
    duration: float,
    out_dir: str | Path,
    settings: RenderSettings = RenderSettings(),
    progress: Progress | None = None,
    gif: str | Path | None = None,
    ghosts: tuple[Pose, ...] = (),
    mp4: str | Path | None = None,
) -> list[Path]:
    """Write ``frame_00000.png``... into ``out_dir`` (created if needed); the paths written.

    ``progress(done, total)`` is called after each frame; ``gif`` also writes an animated GIF
    (needs Pillow), ``mp4`` an H.264 video (needs imageio-ffmpeg); ``ghosts`` are drawn faintly
    in every frame. A missing encoder is reported before any frame is drawn.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    size = (settings.width, settings.height)
    writers: list[FrameWriter] = []
    if gif is not None:
        writers.append(GifWriter(gif, settings.fps))
    if mp4 is not None:
        writers.append(Mp4Writer(mp4, settings.fps, size))
    total = len(frame_times(duration, settings.fps))
    paths: list[Path] = []
    try:
        frames = iter_frames(tree, sample, duration, settings, ghosts=ghosts)
        for k, (_, surface) in enumerate(frames):
            path = out / FRAME_PATTERN.format(k)
            pygame.image.save(surface, str(path))
            paths.append(path)
            for writer in writers:
                writer.add(surface)
            if progress is not None:
                progress(k + 1, total)
    finally:
        for writer in writers:
            writer.close()
    return paths
