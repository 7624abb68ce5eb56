"""Straight-line segments: solving the lines of examples/omx_line.yaml at 100 Hz three ways.

- ``robopose.motion``: the segment tracker (warm damped least squares with the timeline's
  pose as the null-space task, refined until the monotone cubic between samples stays within
  1e-4 × reach), what sampling an Animation runs once per segment;
- ``robopose.solve`` warm: the public solver from the previous sample, sample after sample;
- ``robopose.solve_many``: every sample at once, each started from the timeline's joint-space
  pose at its time.

The three solve the lines' points alone (the tracker with ``turn: free``); a fourth row runs the
tracker on the lines as the file has them, the gripper's direction or pitch held as well.

Per method: the median wall time over the example's lines per second of line, the worst
distance of a sample from its line point [× reach], the largest joint step between samples
[rad] and how far the last sample is from the next key's pose [rad] (0 means it arrives at
the key; anything else is a jump where the line meets the next segment).

    python benchmarks/straight_line_bench.py [--repeats 5]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import robopose
from robopose.config.animation_file import load_animation
from robopose.model.kinematics import forward
from robopose.motion.cartesian import SOLVE_TOLERANCE, LinePath, forget_solved_lines, solve_line, time_law
from robopose.motion.turns import Turn

try:
    from benchmarks.timing import median_time
except ModuleNotFoundError:  # run as a script from benchmarks/
    from timing import median_time  # type: ignore[no-redef]

ROOT = Path(__file__).resolve().parents[1]
RATE = 100.0


def _lines(animation):
    tl = animation.timeline
    for segment, path in animation.paths.items():
        t0, t1 = tl[segment].departure, tl[segment + 1].time
        times = np.linspace(t0, t1, int(np.ceil((t1 - t0) * RATE)) + 1)
        refs = tl.sample_many(times)
        a, b = (forward(tl.tree, refs[i])[path.effector] for i in (0, -1))
        s = time_law(tl[segment].interpolation, (times - t0) / (t1 - t0))
        yield segment, path, times, refs, a + s[:, None] * (b - a)


def tracker(animation) -> list[np.ndarray]:
    """The tracker on the lines' points alone (``turn: free``), the task the solvers below have."""
    forget_solved_lines()
    return [solve_line(animation.timeline, segment, LinePath(path.effector, Turn.FREE)).sample(times)
            for segment, path, times, _, _ in _lines(animation)]


def tracker_turning(animation) -> list[np.ndarray]:
    """The tracker on the lines as the file has them: the gripper's direction or pitch held too."""
    forget_solved_lines()
    return [solve_line(animation.timeline, segment, path).sample(times)
            for segment, path, times, _, _ in _lines(animation)]


def solve_warm(animation) -> list[np.ndarray]:
    tree = animation.tree
    options = robopose.SolveOptions(tolerance=SOLVE_TOLERANCE * tree.reach)
    out = []
    for _, path, _, refs, points in _lines(animation):
        q = [refs[0]]
        for point in points[1:]:
            q.append(robopose.solve(tree, robopose.Pose(tree.names, q[-1], tree=tree),
                                    {path.effector: point}, options).pose.q)
        out.append(np.array(q))
    return out


def solve_batch(animation) -> list[np.ndarray]:
    tree = animation.tree
    options = robopose.SolveOptions(tolerance=SOLVE_TOLERANCE * tree.reach)
    return [robopose.solve_many(tree, refs, {path.effector: points}, options).poses
            for _, path, _, refs, points in _lines(animation)]


def measure(animation, solved: list[np.ndarray]) -> tuple[float, float, float]:
    """(worst distance from the line point [× reach], largest joint step [rad], worst gap
    between the last sample and the next key's pose [rad])."""
    tree = animation.tree
    worst = step = gap = 0.0
    for (_, path, _, refs, points), q in zip(_lines(animation), solved):
        at = np.array([forward(tree, row)[path.effector] for row in q])
        worst = max(worst, float(np.linalg.norm(at - points, axis=1).max()) / tree.reach)
        step = max(step, float(np.abs(np.diff(q, axis=0)).max()))
        gap = max(gap, float(np.abs(q[-1] - refs[-1]).max()))
    return worst, step, gap


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    animation = load_animation(ROOT / "examples" / "omx_line.yaml")
    seconds = sum(times[-1] - times[0] for _, _, times, _, _ in _lines(animation))
    samples = sum(len(times) for _, _, times, _, _ in _lines(animation))
    print(f"examples/omx_line.yaml: {len(animation.paths)} lines, {seconds:.1f} s of line, "
          f"{samples} samples at {RATE:g} Hz; medians of {args.repeats} runs")
    results = {}
    for name, method in (("robopose.motion tracker", tracker), ("robopose.solve warm", solve_warm),
                         ("robopose.solve_many", solve_batch), ("tracker, turns held", tracker_turning)):
        elapsed = median_time(lambda m=method: m(animation), args.repeats)
        worst, step, gap = measure(animation, method(animation))
        results[name] = elapsed
        print(f"  {name:<24} {elapsed * 1000 / seconds:8.1f} ms per line second   "
              f"off the line ≤ {worst:.1e} × reach   step ≤ {step:.3f} rad   "
              f"end vs next key ≤ {gap:.3f} rad")
    base = results["robopose.motion tracker"]
    for name, elapsed in results.items():
        print(f"  {name:<24} {elapsed / base:6.2f}× the tracker's time")


if __name__ == "__main__":
    main()
