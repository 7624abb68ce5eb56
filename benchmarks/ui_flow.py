"""How a joint value flows through the editor: modules from a mouse event to the register write.

Runs the real editor loop (SDL dummy driver) on the OpenMANIPULATOR-X, connected and live on the
simulated bus as ``robopose edit --live`` wires it, and drags joint2 with synthetic mouse
events. With ``sys.setprofile`` it follows every Python call into robopose code and prints:

- **path**: the distinct robopose modules called in one steady drag frame, from the mouse
  event to the driver's Sync Write of Goal Position (the call that puts the dragged value on
  the bus), and how many of them are ui modules;
- **returns**: how many times a call enters a module other than the previous call's, having
  been there before (the spine coming back to a file it had left): on that path, and over the
  first 400 calls into ``robopose.ui`` from the press that starts the drag (drawing included),
  with the modules most returned to.

    python benchmarks/ui_flow.py
"""

from __future__ import annotations

import argparse
import collections
import math
import os
import sys
from pathlib import Path
from types import FrameType
from typing import Any

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame

import robopose
from robopose.cli.edit_panels import with_panels
from robopose.config import load_arm
from robopose.ui.app import run
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.state import Layout, initial_state

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = Path(robopose.__file__).resolve().parent
STEPS = 400
WRITE = "sync_write"  # the driver's Sync Write (drivers' bus layer)


def module_of(frame: FrameType) -> str | None:
    """The robopose module (``ui/app.py``) of ``frame``'s code, or None outside robopose."""
    path = frame.f_code.co_filename
    if not path.startswith(str(PACKAGE)):
        return None
    return Path(path).resolve().relative_to(PACKAGE).as_posix()


class Tracer:
    """Records robopose calls: all of them in the measured frame (until the Sync Write), and
    the ui ones from the drag's press on (the first :data:`STEPS`)."""

    def __init__(self) -> None:
        self.path: list[str] = []
        self.recording_path = False
        self.wrote = False
        self.ui_steps: list[str] = []
        self.recording_steps = False

    def __call__(self, frame: FrameType, event: str, arg: Any) -> None:
        if event != "call":
            return
        module = module_of(frame)
        if module is None:
            return
        if self.recording_path and not self.wrote:
            self.path.append(module)
            if frame.f_code.co_name == WRITE and module.startswith("drivers/"):
                self.wrote = True
        if self.recording_steps and module.startswith("ui/") and len(self.ui_steps) < STEPS:
            self.ui_steps.append(module)


def returns(steps: list[str]) -> tuple[int, collections.Counter[str]]:
    """Calls that enter a module other than the previous call's, having been in it before."""
    seen: set[str] = set()
    count: collections.Counter[str] = collections.Counter()
    previous = None
    for module in steps:
        if module != previous and module in seen:
            count[module] += 1
        seen.add(module)
        previous = module
    return sum(count.values()), count


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args(argv)
    arm = load_arm(ROOT / "configs" / "openmanipulator_x.yaml")
    state = initial_state(arm, layout=Layout(1280, 800))
    args = argparse.Namespace(port="sim://", connect=True, live=True, animation=None, play=False)
    state, runtime = with_panels(state, arm, args)
    geo = arm_geometry(state.tree, state.doc.pose)
    i = state.tree.index("joint2")
    x0, y0 = (float(v) for v in state.camera.project(geo.positions[i])[0])
    tracer = Tracer()
    settle, measured = 40, 60  # frames before the press (live's soft start ends); the sample

    def script(k: int, s: Any) -> None:
        if k == settle:
            sys.setprofile(tracer)
            tracer.recording_steps = True
            pygame.event.post(pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(x0, y0), button=1))
            return
        if k > settle:
            a = 2 * math.pi * (k - settle) / 60
            tracer.recording_path = k == measured
            pygame.event.post(pygame.event.Event(
                pygame.MOUSEMOTION, pos=(x0 + 30 * math.sin(a), y0 + 30 * (1 - math.cos(a))),
                rel=(0, 0), buttons=(1, 0, 0)))

    try:
        result = run(state, max_frames=measured + 2, fps=None, before_frame=script,
                     runner=runtime)
    finally:
        sys.setprofile(None)
    hw = result.state.hardware
    if not hw.live or result.state.drag is None:
        raise SystemExit(f"the drag did not run live: live={hw.live}, fault={hw.fault}")
    if not tracer.wrote:
        raise SystemExit("no Sync Write was seen in the measured frame")
    distinct = list(dict.fromkeys(tracer.path))
    ui = [m for m in distinct if m.startswith("ui/")]
    total, by_module = returns(tracer.ui_steps)
    on_path, _ = returns(tracer.path)
    on_ui_path, path_modules = returns([m for m in tracer.path if m.startswith("ui/")])
    print(f"path of a dragged joint value, mouse event -> Sync Write ({len(tracer.path)} calls):")
    print(f"  {len(distinct)} distinct robopose modules, {len(ui)} of them in ui:")
    print("    " + " ".join(ui))
    print(f"  returns to a module left earlier on that path: {on_path} (in ui: {on_ui_path}: "
          + ", ".join(f"{m} {n}" for m, n in path_modules.most_common(4)) + ")")
    print(f"returns to a ui module left earlier, first {len(tracer.ui_steps)} ui calls from the "
          f"press: {total}")
    print("    " + ", ".join(f"{m} {n}" for m, n in by_module.most_common(6)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
