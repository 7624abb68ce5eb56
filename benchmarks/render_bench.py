"""Rendering benchmark: frame time at 1280×720 of the bundled wave on the OpenMANIPULATOR-X.

Measures, in one run and on the same frames:

- ``draw``: robopose's drawing of each frame (antialiased, labels, limit arcs, key ghosts);
- ``draw, no AA``: the same without antialiasing;
- ``fill+flip``: the peer, the least a pygame frame costs (fill the window and flip it);
- ``png``: writing one frame to disk (what ``robopose render`` adds per frame).

    python benchmarks/render_bench.py            # 3 passes over the animation at 30 fps
    python benchmarks/render_bench.py --quick
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame

from robopose.config import load_arm
from robopose.config.animation_file import load_animation
from robopose.ui.draw.geometry import Scene
from robopose.ui.draw.render import RenderSettings, frame_times, framed_camera
from robopose.ui.draw.scene import draw_scene
from robopose.ui.draw.style import DrawOptions

ROOT = Path(__file__).resolve().parents[1]
SIZE = (1280, 720)


def median_ms(step: Callable[[float], None], times, passes: int) -> float:
    """Median CPU time [ms] of ``step`` over ``times``: steadier than wall time when others
    share the machine."""
    samples = []
    for _ in range(passes):
        for t in times:
            start = time.process_time()
            step(float(t))
            samples.append(time.process_time() - start)
    return statistics.median(samples) * 1e3


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one pass at 10 fps")
    args = parser.parse_args(argv)
    passes, fps = (1, 10.0) if args.quick else (3, 30.0)

    arm = load_arm(ROOT / "configs" / "openmanipulator_x.yaml")
    animation = load_animation(ROOT / "examples" / "omx_wave.yaml", arm=arm)
    tree, timeline = arm.tree, animation.timeline
    ghosts = tuple(timeline.sample(k.time) for k in timeline.keys)
    settings = RenderSettings(fps=fps, width=SIZE[0], height=SIZE[1])
    camera = framed_camera(tree, animation.sample, animation.duration, settings)
    times = frame_times(animation.duration, fps)
    surface = pygame.Surface(SIZE)

    def draw(options: DrawOptions) -> Callable[[float], None]:
        def step(t: float) -> None:
            draw_scene(surface, camera, Scene(tree, animation.sample(t), ghosts=ghosts),
                       options=options)
        return step

    pygame.display.init()
    window = pygame.display.set_mode(SIZE)

    def fill_flip(_: float) -> None:
        window.fill((24, 27, 34))
        pygame.display.flip()

    tmp = Path(tempfile.mkdtemp())

    def png(_: float) -> None:
        pygame.image.save(surface, str(tmp / "frame.png"))

    results = {
        "draw": median_ms(draw(DrawOptions()), times, passes),
        "draw, no AA": median_ms(draw(DrawOptions(antialias=False)), times, passes),
        "fill+flip": median_ms(fill_flip, times, passes),
        "png": median_ms(png, times[:20], 1),
    }
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{len(times)} frames x {passes} passes at {SIZE[0]}x{SIZE[1]} "
          f"({len(tree)} joints, {len(ghosts)} ghosts), median CPU time per frame, "
          f"load average {load:.1f}")
    for name, ms in results.items():
        print(f"  {name:<12} median {ms:7.2f} ms/frame  ({1000 / ms:7.1f} frames/s)")
    print(f"  ratio draw / draw no AA: {results['draw'] / results['draw, no AA']:.2f}")
    print(f"  ratio draw / fill+flip:  {results['draw'] / results['fill+flip']:.2f}")
    print(f"  render to PNG: {1000 / (results['draw'] + results['png']):.1f} frames/s")
    pygame.display.quit()
    return 0


if __name__ == "__main__":
    sys.exit(main())
