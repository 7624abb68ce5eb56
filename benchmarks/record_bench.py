"""Key reduction of a recording: 60 s at 100 Hz on the 6 joints of the Koch v1.1 arm.

The recording is a person posing the limp arm: each joint moves between random poses
(minimum-jerk moves of 0.4-2.5 s, pauses of up to 1.5 s), with a slight tremor, read in whole
servo ticks as the bus reports them. Times ``reduce_keys`` (CPU time, wall time in brackets;
the timeline built included), checks the timeline it returns against every sample, and
compares its keys with the fewest a fixed step needs for the same error: key frames every k
samples on every joint (the coarsest k within the tolerance), and, kinder to the peer, the
coarsest k of each joint on its own. Prints medians and the ratios.

    python benchmarks/record_bench.py [--repeats 9] [--tolerance 0.5] [--seed 1]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

from robopose.config import load_arm
from robopose.motion import joint_tolerances, reduce_keys
from robopose.motion.key_reduction import smooth_curve

ROOT = Path(__file__).resolve().parents[1]
SECONDS, RATE = 60.0, 100.0  # [s], [Hz]
TICK = 2.0 * math.pi / 4096  # [rad] one tick of the arm's XL330/XL430 servos


def recording(arm, seed: int) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """``(joints, times, values)``: a hand-posed motion, in whole ticks."""
    rng = np.random.default_rng(seed)
    joints = arm.tree.independent
    t = np.arange(round(SECONDS * RATE) + 1) / RATE
    values = np.empty((len(t), len(joints)))
    for j, name in enumerate(joints):
        joint = arm.tree.joint(name)
        lo, hi = joint.lower * 0.7 + joint.upper * 0.3, joint.lower * 0.3 + joint.upper * 0.7
        q, at = rng.uniform(lo, hi), 0.0
        column = np.full(len(t), q)
        while at <= t[-1]:
            move, pause, goal = rng.uniform(0.4, 2.5), rng.uniform(0.0, 1.5), rng.uniform(lo, hi)
            s = np.clip((t - at) / move, 0.0, 1.0)
            inside = t >= at
            column[inside] = (q + (goal - q) * (10 * s**3 - 15 * s**4 + 6 * s**5))[inside]
            q, at = goal, at + move + pause
        tremor = 0.002 * np.sin(2 * math.pi * rng.uniform(6.0, 10.0) * t + rng.uniform(0, 6))
        values[:, j] = np.round((column + tremor) / TICK) * TICK
    return joints, t, values


def coarsest_fixed_step(t: np.ndarray, v: np.ndarray, tol: float) -> int:
    """The largest k such that a smooth curve through every k-th sample (and the last) stays
    within ``tol`` of ``v`` at every sample."""
    for k in range(len(t) - 1, 0, -1):
        picks = np.unique(np.append(np.arange(0, len(t), k), len(t) - 1))
        if np.abs(smooth_curve(t, v, picks) - v).max() <= tol:
            return k
    return 1


def timed(fn, repeats: int) -> tuple[float, float, object]:
    cpu, wall, result = [], [], None
    for _ in range(repeats):
        c0, w0 = time.process_time(), time.perf_counter()
        result = fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--tolerance", type=float, default=0.5, help="[degrees] (default 0.5)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    arm = load_arm(ROOT / "configs" / "koch_v1_1.yaml")
    joints, t, values = recording(arm, args.seed)
    tol = joint_tolerances(arm.tree, joints, math.radians(args.tolerance))
    cpu, wall, reduction = timed(lambda: reduce_keys(arm.tree, joints, t, values, tol), args.repeats)
    columns = [arm.tree.index(n) for n in joints]
    error = np.abs(reduction.timeline.sample_many(t)[:, columns] - values)
    within = bool(np.all(error <= tol))

    print(f"key reduction: {SECONDS:g} s at {RATE:g} Hz on {len(joints)} joints ({arm.name}), "
          f"{len(t)} samples, tolerance {args.tolerance:g}°, median of {args.repeats}")
    print(f"  reduce_keys            {cpu * 1e3:7.2f} ms CPU ({wall * 1e3:.2f} wall)   "
          f"goal 50 ms: {'meets' if cpu <= 0.05 else 'misses'}")
    print(f"  worst error            {math.degrees(float(error.max())):.4f}° at the samples "
          f"(through the timeline): {'within' if within else 'OUTSIDE'} the tolerance")
    print(f"  keys kept              {reduction.total_keys} joint keys in {len(reduction.timeline)} "
          f"key frames ({', '.join(f'{n} {k}' for n, k in zip(joints, reduction.keys))})")
    shared = min(coarsest_fixed_step(t, values[:, j], tol[j]) for j in range(len(joints)))
    shared_keys = len(np.unique(np.append(np.arange(0, len(t), shared), len(t) - 1))) * len(joints)
    own = [coarsest_fixed_step(t, values[:, j], tol[j]) for j in range(len(joints))]
    own_keys = sum(len(np.unique(np.append(np.arange(0, len(t), k), len(t) - 1))) for k in own)
    print(f"  fixed step, all joints every {shared} samples: {shared_keys} joint keys   "
          f"ratio {shared_keys / reduction.total_keys:.2f}")
    print(f"  fixed step per joint ({', '.join(str(k) for k in own)} samples): {own_keys} joint keys   "
          f"ratio {own_keys / reduction.total_keys:.2f}")


if __name__ == "__main__":
    main()
