"""Editor benchmark: frame time at 1280×800 while a target is dragged (events → solve → draw → flip).

Runs the real editor loop (SDL dummy driver, no frame cap) with mouse events posted before each
frame: a press on a target, then a motion every frame along a circle, so every frame re-solves
warm-started and redraws. Two arms: the OpenMANIPULATOR-X with one target, and a generated
30-joint branching tree with 4 targets. The peer is the same loop with no events (draw and flip
only), in the same run. Goals: median ≤ 8 ms (OMX) and ≤ 16 ms (30 joints).

The OpenMANIPULATOR-X is measured again with its collision display off (the arm without its
``collision:`` section), on (links in contact drawn red, the clearance in the status bar, one
query per pose change), and on with targets solved clear of collisions (the editor's default),
in the same run, taking turns over three rounds. Goal: within 1 ms of off.

A third case plays an animation on the timeline with live mode streaming every frame's pose to
the simulated bus through the driver (Sync Write + Sync Read through dynamixel-sdk, the servos
answering from robopose.sim); its peer is the same playback with no bus. Goal: median ≤ 10 ms
(OMX). Playback is measured with the dope sheet hidden (as before it existed) and shown.

The dope sheet case: a 10-joint arm with 200 key frames (each setting 4 to 10 joints), the
dope sheet and the curves view open on three joints, 20 selected keys dragged back and forth
along the time axis (snapping on, so the keys jump frame to frame); its peer is the same
window with no events. Goal: median ≤ 8 ms.

    python benchmarks/editor_bench.py            # 400 frames per case
    python benchmarks/editor_bench.py --quick    # 80
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np
import pygame

from robopose.config import load_arm
from robopose.model import Arm, Effector, Joint, JointKind, JointTree, forward
from robopose.ui.app import run
from robopose.ui.document import Target
from robopose.ui.state import Layout, framed, initial_state

ROOT = Path(__file__).resolve().parents[1]
LAYOUT = Layout(1280, 800)


def branching_tree(joints: int = 30, branches: int = 4, seed: int = 7) -> JointTree:
    """A trunk and ``branches`` limbs, ``joints`` joints in all, axes alternating y/z/x."""
    rng = np.random.default_rng(seed)
    axes = [(0, 1, 0), (0, 0, 1), (1, 0, 0)]
    trunk = joints - branches * ((joints - 2) // branches)
    out = []
    for k in range(trunk):
        parent = out[-1].name if out else None
        out.append(Joint(f"t{k}", parent, JointKind.REVOLUTE, axes[k % 3], (0, 0, 0.08),
                         lower=-2.0, upper=2.0))
    per = (joints - trunk) // branches
    effectors = []
    for b in range(branches):
        parent = out[trunk - 1].name
        angle = 2 * math.pi * b / branches
        for k in range(per):
            xyz = (0.06 * math.cos(angle), 0.06 * math.sin(angle), 0.02) if k == 0 else (0.06, 0, 0)
            name = f"b{b}_{k}"
            out.append(Joint(name, parent, JointKind.REVOLUTE, axes[(k + b) % 3], xyz,
                             lower=-2.0, upper=2.0))
            parent = name
        effectors.append(Effector(f"hand{b}", parent, (0.05, 0, 0)))
    tree = JointTree(out, effectors)
    assert len(tree) == joints, len(tree)
    rng.random()
    return tree


def with_targets(state, names, pose):
    """``state`` with a target on each effector in ``names``, at where ``pose`` puts it."""
    points = forward(state.tree, pose)
    doc = state.doc
    for n in names:
        doc = doc.with_target(Target(n, tuple(float(v) for v in points[n])))
    camera = framed(state.camera, state.tree, [state.doc.pose, pose], [points[n] for n in names])
    return replace(state, doc=doc, camera=camera)


def measure(state, drag: str | None, frames: int) -> tuple[float, float]:
    """Median frame time [ms] of ``frames`` frames, dragging target ``drag`` (None: no events).

    Returns (CPU time, wall time): the loop's clock is this process's CPU time, which other
    programs on a shared machine disturb far less than the wall clock.
    """
    x0, y0 = 0.0, 0.0
    if drag is not None:
        x0, y0 = state.camera.project(np.array(state.doc.target(drag).position))[0]
    walls: list[float] = []

    def script(frame, _):
        walls.append(time.perf_counter())
        if drag is None:
            return
        if frame == 0:
            pygame.event.post(pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(x0, y0), button=1))
            return
        a = 2 * math.pi * frame / 120
        x, y = x0 + 40 * math.sin(a), y0 + 40 * (1 - math.cos(a))
        pygame.event.post(pygame.event.Event(pygame.MOUSEMOTION, pos=(x, y), rel=(0, 0),
                                             buttons=(1, 0, 0)))

    result = run(state, max_frames=frames + 10, clock=time.process_time, fps=None,
                 before_frame=script)
    if drag is not None:
        assert result.state.drag is not None, "the drag did not start on the target"
    wall = statistics.median(np.diff(walls[10:])) * 1e3
    return statistics.median(result.frame_times[10:]) * 1e3, wall


def measure_playback(frames: int, live: bool, sheet: bool = False) -> tuple[float, float]:
    """Median frame time [ms] (CPU, wall) while examples/omx_wave.yaml plays on the timeline,
    streamed live to a simulated bus when ``live``, with the dope sheet shown when ``sheet``."""
    from robopose.cli.edit_panels import SimPorts
    from robopose.config.animation_file import load_animation
    from robopose.drivers import open_live_follower
    from robopose.motion import Loop
    from robopose.ui import effects as fx
    from robopose.ui.hardware.ports import follow_ports
    from robopose.ui.hardware.session import HardwareSession
    from robopose.ui.hardware.state import LinkStatus
    from robopose.ui.runner import Runner
    from robopose.ui.timeline.state import initial_timeline

    arm = load_arm(ROOT / "configs" / "openmanipulator_x.yaml")
    animation = load_animation(ROOT / "examples" / "omx_wave.yaml", arm).with_loop(Loop.infinite())
    state = initial_state(arm, layout=LAYOUT)
    # The servos start at the first key, so live mode's soft start (the playhead waits for it)
    # takes a frame or two and every measured frame plays.
    state = replace(state, doc=replace(state.doc, pose=animation.first_pose.clip(arm.tree)))
    timeline = initial_timeline(arm, animation)
    timeline = replace(timeline, playback=replace(timeline.playback, playing=True))
    if hasattr(timeline, "sheet"):  # the dope sheet hidden: the window as before it existed
        timeline = replace(timeline, sheet=replace(timeline.sheet, shown=sheet))
    effects = (fx.Connect("sim://"), fx.Live(True)) if live else ()
    state = replace(state, timeline=timeline, effects=effects)
    connect = follow_ports(open_live_follower, SimPorts(arm, animation.first_pose))
    hardware = HardwareSession(arm, connect) if live else None
    walls: list[float] = []
    result = run(state, max_frames=frames + 10, clock=time.process_time, fps=None,
                 before_frame=lambda k, s: walls.append(time.perf_counter()),
                 runner=Runner(hardware))
    if live:
        hw = result.state.hardware
        assert hw.live and hw.status is LinkStatus.CONNECTED, hw.fault or hw.check
        assert not hw.settling and result.state.timeline.playhead > 0.5 * frames * 1e-3
    wall = statistics.median(np.diff(walls[10:])) * 1e3
    return statistics.median(result.frame_times[10:]) * 1e3, wall


def dope_state(keys: int = 200, seed: int = 3):
    """A 10-joint arm with ``keys`` key frames 0.2 s apart, each setting 4 to 10 joints, and
    20 keys on three joints selected (so the curves view shows those three)."""
    from robopose.motion import Keyframe, PartialPose, Timeline
    from robopose.ui.timeline.state import initial_timeline, with_animation

    tree = branching_tree(10, 2)
    arm = Arm("branching 10", tree)
    rng = np.random.default_rng(seed)
    frames = []
    for k in range(keys):
        count = int(rng.integers(4, len(tree) + 1))
        names = [str(n) for n in rng.choice(tree.names, count, replace=False)]
        if k == 0:
            names = list(tree.names)
        frames.append(Keyframe(0.2 * k, PartialPose(tree, {n: float(rng.uniform(-1.5, 1.5))
                                                          for n in names})))
    timeline = initial_timeline(arm)
    animation = timeline.animation.with_timeline(Timeline(tree, frames))
    chosen = ("t0", "t1", "b0_0")
    cells = [(i, n) for i in range(100, keys) for n in chosen if n in Timeline(tree, frames)
             .resolved(i)][:20]
    timeline = with_animation(replace(timeline, playhead=20.0), animation)
    timeline = replace(timeline, sheet=replace(timeline.sheet, selection=frozenset(cells),
                                               shown=True))
    state = initial_state(arm, layout=LAYOUT)
    return replace(state, timeline=timeline)


def measure_dope(frames: int, dragging: bool) -> tuple[float, float, int]:
    """Median frame time [ms] (CPU, wall) with the dope sheet open, dragging 20 selected keys
    (or not), and how many key frames the last drag frame moved."""
    from robopose.ui.timeline import dope_commands as dk
    from robopose.ui.timeline.dope_base import rows, window
    from robopose.ui.timeline.dope_layout import ROW_H
    from robopose.ui.timeline.dope_panel import sheet_layout
    from robopose.ui.timeline.sheet_sync import settle_sheet

    state = settle_sheet(dope_state(), dk.FocusSheet(True))
    ts = state.timeline
    lay = sheet_layout(state)
    start, span = window(ts)
    first = min(ts.sheet.selection)
    row = next(k for k, r in enumerate(rows(ts)) if r.joint == first[1])
    x0 = lay.time_to_x(ts.timeline[first[0]].time, start, span)
    y0 = lay.row_y(row) + ROW_H // 2
    walls: list[float] = []

    def script(frame, _):
        walls.append(time.perf_counter())
        if not dragging:
            return
        if frame == 0:
            pygame.event.post(pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(x0, y0), button=1))
            return
        x = x0 + 60 * math.sin(2 * math.pi * frame / 90)
        pygame.event.post(pygame.event.Event(pygame.MOUSEMOTION, pos=(x, y0), rel=(0, 0),
                                             buttons=(1, 0, 0)))

    result = run(state, max_frames=frames + 10, clock=time.process_time, fps=None,
                 before_frame=script)
    sheet = result.state.timeline.sheet
    if dragging:
        assert sheet.drag is not None and len(sheet.selection) == 20, "the drag did not start"
    moved = len({i for i, _ in sheet.selection})
    wall = statistics.median(np.diff(walls[10:])) * 1e3
    return statistics.median(result.frame_times[10:]) * 1e3, wall, moved


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="80 frames per case")
    args = parser.parse_args(argv)
    frames = 80 if args.quick else 400

    omx = initial_state(load_arm(ROOT / "configs" / "openmanipulator_x.yaml"), layout=LAYOUT)
    omx_pose = omx.tree.pose(joint1=0.3, joint2=-0.3, joint3=0.2, joint4=0.6)
    omx = with_targets(omx, ["end_effector"], omx_pose)

    tree = branching_tree()
    big = initial_state(Arm("branching 30", tree), layout=LAYOUT)
    rng = np.random.default_rng(1)
    big_pose = tree.pose({n: float(rng.uniform(-0.6, 0.6)) for n in tree.names})
    big = with_targets(big, list(tree.effector_names), big_pose)

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"frame time at {LAYOUT.width}x{LAYOUT.height}, {frames} frames per case, medians "
          f"(CPU time; wall in brackets; load average {load:.1f} on {os.cpu_count()} cores)")
    for label, state, drag, goal in (
        ("OpenMANIPULATOR-X, 1 target", omx, "end_effector", 8.0),
        ("30 joints, 4 targets", big, "hand0", 16.0),
    ):
        dragging, dragging_wall = measure(state, drag, frames)
        idle, idle_wall = measure(state, None, frames)
        verdict = "meets" if dragging <= goal else "misses"
        print(f"  {label:<28} drag {dragging:6.2f} ms ({dragging_wall:6.2f})   "
              f"idle {idle:6.2f} ms ({idle_wall:6.2f})   ratio {dragging / idle:4.2f}   "
              f"goal {goal:g} ms: {verdict}")
    arm = omx.doc.arm
    bare = replace(omx, doc=replace(omx.doc, arm=replace(arm, collision=None)))
    rows = (("off (no collision geometry)", bare), ("on, avoidance off", replace(omx, avoid=False)),
            ("on, avoidance on (default)", omx))
    # The three take turns, three rounds, so a burst of other load on a shared machine falls
    # on all of them alike; each figure is the median of its rounds.
    rounds: dict[str, list[tuple[float, float]]] = {label: [] for label, _ in rows}
    for _ in range(3):
        for label, state in rows:
            rounds[label].append((measure(state, "end_effector", frames)[0],
                                  measure(state, None, frames)[0]))
    print("  OpenMANIPULATOR-X collision display (drag / idle, CPU time, median of 3 rounds):")
    base = None
    for label, _ in rows:
        dragging = statistics.median(d for d, _ in rounds[label])
        idle = statistics.median(i for _, i in rounds[label])
        base = base or (dragging, idle)
        verdict = "meets" if dragging - base[0] <= 1.0 and idle - base[1] <= 1.0 else "misses"
        print(f"    {label:<28} drag {dragging:6.2f} ms ({dragging - base[0]:+5.2f})   "
              f"idle {idle:6.2f} ms ({idle - base[1]:+5.2f})   within 1 ms of off: {verdict}")
    streaming, streaming_wall = measure_playback(frames, live=True)
    screen, screen_wall = measure_playback(frames, live=False)
    verdict = "meets" if streaming <= 10.0 else "misses"
    print(f"  {'OMX playback, live on sim://':<28} play {streaming:6.2f} ms ({streaming_wall:6.2f})"
          f"   no bus {screen:6.2f} ms ({screen_wall:6.2f})   ratio {streaming / screen:4.2f}   "
          f"goal 10 ms: {verdict}")
    with_sheet, with_sheet_wall = measure_playback(frames, live=False, sheet=True)
    print(f"  {'OMX playback, dope sheet':<28} play {with_sheet:6.2f} ms ({with_sheet_wall:6.2f})"
          f"   sheet hidden {screen:6.2f} ms   ratio {with_sheet / screen:4.2f}")
    dragging, dragging_wall, moved = measure_dope(frames, dragging=True)
    idle, idle_wall, _ = measure_dope(frames, dragging=False)
    verdict = "meets" if dragging <= 8.0 else "misses"
    print(f"  {'dope sheet, 10 j, 200 keys':<28} drag {dragging:6.2f} ms ({dragging_wall:6.2f})   "
          f"idle {idle:6.2f} ms ({idle_wall:6.2f})   ratio {dragging / idle:4.2f}   "
          f"goal 8 ms: {verdict}  (20 keys in {moved} key frames dragged, curves on 3 joints)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
