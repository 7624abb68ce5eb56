"""``robopose render CONFIG ANIMATION --out DIR``: draw every frame of an animation to PNG files."""

from __future__ import annotations

import argparse
import sys
import time
from typing import TextIO

from robopose.cli import options

VIEWS = ("front", "side", "top", "iso", "perspective")


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "render",
        help="render an animation to numbered PNG frames (and a GIF or MP4)",
        description="Render every frame of ANIMATION, played on the arm of CONFIG, headless to "
        "DIR/frame_00000.png, frame_00001.png, ... at the given rate and size. A progress bar "
        "goes to stderr. --gif also writes an animated GIF (needs Pillow: robopose[media]), --mp4 "
        "an H.264 video (needs imageio-ffmpeg: robopose[video]).",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    parser.add_argument("animation", help="animation file (.yaml)")
    parser.add_argument("--out", required=True, metavar="DIR", help="directory for the PNG frames")
    parser.add_argument("--fps", type=float, default=30.0,
                        help=f"frames per second (default 30, at most {options.MAX_FPS:g}); at most "
                        f"{options.MAX_FRAMES:,} frames")
    parser.add_argument("--size", default="1280x720",
                        help=f"frame size WxH in px (default 1280x720, at most {options.MAX_FRAME_SIDE} "
                        "a side)")
    parser.add_argument(
        "--view", choices=VIEWS, default=None,
        help="camera direction (default: along the normal of a planar arm, else iso)",
    )
    parser.add_argument("--gif", metavar="FILE", default=None, help="also write an animated GIF")
    parser.add_argument("--mp4", metavar="FILE", default=None,
                        help="also write an H.264 MP4 (needs imageio-ffmpeg: robopose[video])")
    parser.add_argument(
        "--keys", action="store_true", help="draw the key frame poses as faint ghosts"
    )
    parser.add_argument("--no-labels", action="store_true", help="leave out joint names")
    parser.add_argument("--no-grid", action="store_true", help="leave out the ground grid")
    return parser


class ProgressBar:
    """A one-line text progress bar redrawn in place on ``stream`` when it is a terminal."""

    def __init__(self, stream: TextIO, label: str = "frames", width: int = 30) -> None:
        self._stream = stream
        self._label = label
        self._width = width
        self._start = time.monotonic()
        self._tty = stream.isatty()

    def __call__(self, done: int, total: int) -> None:
        filled = int(self._width * done / max(total, 1))
        bar = "#" * filled + "." * (self._width - filled)
        elapsed = time.monotonic() - self._start
        rate = done / elapsed if elapsed > 0 else 0.0
        line = f"[{bar}] {done}/{total} {self._label} ({rate:.1f}/s)"
        if self._tty:
            self._stream.write(f"\r{line}" + ("\n" if done >= total else ""))
        elif done >= total:  # a log or a pipe gets the last state only, not every redraw
            self._stream.write(f"{line}\n")
        self._stream.flush()


def run(args: argparse.Namespace) -> int:
    import os

    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # no window is ever opened
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

    from robopose.config import load_arm
    from robopose.config.animation_file import load_animation
    from robopose.ui.draw.camera import ViewPreset
    from robopose.ui.draw.render import RenderSettings, parse_size, render_frames
    from robopose.ui.draw.style import DrawOptions

    options.fps(args.fps)
    width, height = options.frame_size(*parse_size(args.size))
    settings = RenderSettings(
        fps=args.fps,
        width=width,
        height=height,
        view=ViewPreset.parse(args.view) if args.view else None,
        options=DrawOptions(labels=not args.no_labels, grid=not args.no_grid),
    )
    arm = load_arm(args.config)
    animation = load_animation(args.animation, arm=arm)
    options.count(animation.duration, args.fps, options.MAX_FRAMES, "--fps", "frames")
    timeline = animation.timeline
    ghosts = tuple(timeline.sample(key.time) for key in timeline.keys) if args.keys else ()
    paths = render_frames(
        arm.tree,
        animation.sample,
        float(animation.duration),
        args.out,
        settings,
        progress=ProgressBar(sys.stderr),
        gif=args.gif,
        ghosts=ghosts,
        mp4=args.mp4,
    )
    extras = [str(p) for p in (args.gif, args.mp4) if p]
    print(f"wrote {len(paths)} frames to {args.out}" + "".join(f" and {e}" for e in extras))
    return 0
