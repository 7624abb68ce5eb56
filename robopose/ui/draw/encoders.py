"""Encoders that turn rendered frames into one file: an animated GIF (Pillow), an MP4 (ffmpeg).

Both libraries are optional extras; a missing one is reported with the command that installs it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

import pygame

from robopose.errors import RoboposeError


class FrameWriter(Protocol):
    def add(self, surface: pygame.Surface) -> None: ...

    def close(self) -> None: ...


class GifWriter:
    """Collects frames and writes them as one looping GIF with Pillow."""

    def __init__(self, path: str | Path, fps: float) -> None:
        try:
            from PIL import Image
        except ImportError:
            raise RoboposeError(
                "writing a GIF needs Pillow: pip install 'robopose[media]' (or pip install Pillow)"
            ) from None
        self._image = Image
        self._path = Path(path)
        self._frame_ms = max(10, round(1000.0 / fps / 10.0) * 10)  # GIF counts 1/100 s
        self._frames: list = []

    def add(self, surface: pygame.Surface) -> None:
        size = surface.get_size()
        rgb = self._image.frombytes("RGB", size, pygame.image.tobytes(surface, "RGB"))
        self._frames.append(rgb.quantize(colors=128, method=self._image.Quantize.FASTOCTREE))

    def close(self) -> None:
        if not self._frames:  # rendering stopped before the first frame: write nothing
            return
        self._path.parent.mkdir(parents=True, exist_ok=True)
        first, *rest = self._frames
        first.save(self._path, save_all=True, append_images=rest, duration=self._frame_ms,
                   loop=0, optimize=False)


class Mp4Writer:
    """Streams frames into an H.264 MP4 through the ffmpeg binary that imageio-ffmpeg ships."""

    def __init__(self, path: str | Path, fps: float, size: tuple[int, int]) -> None:
        try:
            import imageio_ffmpeg
        except ImportError:
            raise RoboposeError(
                "writing an MP4 needs imageio-ffmpeg: pip install 'robopose[video]' "
                "(or pip install imageio-ffmpeg)"
            ) from None
        if size[0] % 2 or size[1] % 2:
            raise RoboposeError(f"an MP4 needs an even frame size, got {size[0]}x{size[1]}")
        self._path = Path(path)
        self._path.parent.mkdir(parents=True, exist_ok=True)
        self._size = size
        self._frames = 0
        # macro_block_size 2: keep any even size as it is instead of scaling to multiples of 16.
        self._pipe = imageio_ffmpeg.write_frames(
            str(self._path), size, fps=fps, codec="libx264", pix_fmt_out="yuv420p",
            macro_block_size=2, quality=8,
        )
        self._pipe.send(None)  # start the generator

    def add(self, surface: pygame.Surface) -> None:
        if surface.get_size() != self._size:
            raise RoboposeError(f"frame size {surface.get_size()} differs from {self._size}")
        self._pipe.send(pygame.image.tobytes(surface, "RGB"))
        self._frames += 1

    def close(self) -> None:
        self._pipe.close()
        if not self._frames:
            self._path.unlink(missing_ok=True)
