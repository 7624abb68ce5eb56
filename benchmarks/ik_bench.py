"""Inverse-kinematics benchmark: robopose.solve against ikpy on the same targets, same run.

For every case, random in-limit configurations (seeded) give reachable targets; each is solved
from the zero pose at tolerances 1e-3 and 1e-6 × the arm's reach. Success is checked with the
model's own forward kinematics, not the solver's word, and every result is checked against the
joint limits. The warm-start mode follows smooth paths (joint-space blends between random
configurations), each solve starting from the previous solution, as when dragging in the editor.

    python benchmarks/ik_bench.py              # 500 targets per case
    python benchmarks/ik_bench.py --quick      # 60 targets, fewer paths
    python benchmarks/ik_bench.py --cases omx,tree --no-ikpy
    python benchmarks/ik_bench.py --clock cpu  # this thread's CPU time: steadier on a busy machine

Times are per solve call, wall clock by default. ``--clock cpu`` counts only the CPU time of the
calling thread, which leaves out time the process waits for a core others are using (it would
also leave out any helper threads ikpy's numpy started, in ikpy's favour).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from ik_cases import CASES, Case, ikpy_chain

from robopose.model import forward
from robopose.solver import Ordering, SolveOptions, solve

TOLERANCES = (1e-3, 1e-6)
CLOCKS = {"wall": time.perf_counter, "cpu": time.thread_time}
clock = time.perf_counter


def random_targets(case: Case, count: int, seed: int) -> list[dict[str, np.ndarray]]:
    """Targets reached by ``count`` uniformly random in-limit configurations."""
    rng = np.random.default_rng(seed)
    tree = case.tree
    out = []
    for _ in range(count):
        points = forward(tree, rng.uniform(tree.lower, tree.upper))
        out.append({e: points[e] for e in case.effectors})
    return out


def smooth_paths(case: Case, paths: int, steps: int, seed: int) -> list[list[dict[str, np.ndarray]]]:
    """``paths`` target paths of ``steps`` points each, eased between random configurations."""
    rng = np.random.default_rng(seed)
    tree = case.tree
    out = []
    for _ in range(paths):
        a, b = rng.uniform(tree.lower, tree.upper), rng.uniform(tree.lower, tree.upper)
        path = []
        for s in np.linspace(0.0, 1.0, steps):
            blend = s * s * (3.0 - 2.0 * s)
            points = forward(tree, a + (b - a) * blend)
            path.append({e: points[e] for e in case.effectors})
        out.append(path)
    return out


def worst_error(case: Case, q, targets) -> float:
    points = forward(case.tree, q)
    return max(float(np.linalg.norm(points[e] - t)) for e, t in targets.items())


class Tally:
    """Times [s], successes and limit checks of one solver on one workload."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.ok = 0
        self.in_limits = 0

    def add(self, seconds: float, error: float, tol: float, inside: bool) -> None:
        self.times.append(seconds)
        self.ok += error <= tol
        self.in_limits += inside

    def row(self, label: str, ratio_to: Tally | None = None) -> str:
        n = len(self.times)
        ms = np.array(self.times) * 1e3
        text = (
            f"  {label:<22} success {100.0 * self.ok / n:6.2f}%  median {np.median(ms):8.3f} ms"
            f"  p95 {np.percentile(ms, 95):8.3f} ms  in limits {self.in_limits}/{n}"
        )
        if ratio_to is not None:
            text += f"  ikpy/robopose median {np.median(ratio_to.times) / np.median(self.times):6.1f}×"
        return text

    @property
    def median(self) -> float:
        return float(np.median(self.times))


#: Plain CCD as in the original editor: tip first, no polish, no restarts.
PLAIN = SolveOptions(ordering=Ordering.TIP_FIRST, polish=False, restarts=0, iterations_per_attempt=500)


def run_robopose(case: Case, targets, tol: float, options: SolveOptions) -> Tally:
    tree, tally = case.tree, Tally()
    zero = tree.zero_pose()
    options = replace(options, tolerance=tol)
    for t in targets:
        start = clock()
        result = solve(tree, zero, t, options)
        elapsed = clock() - start
        tally.add(elapsed, worst_error(case, result.pose, t), tol, tree.within_limits(result.pose))
    return tally


def ikpy_solver(case: Case) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """A function (target, start q) -> q using ikpy with its default settings."""
    chain = ikpy_chain(case.tree, case.effectors[0])

    def run(target: np.ndarray, q0: np.ndarray) -> np.ndarray:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # ikpy warns about starts on a bound
            full = chain.inverse_kinematics(target, initial_position=np.concatenate([[0.0], q0, [0.0]]))
        return np.asarray(full[1:-1], dtype=float)

    return run


def inside(case: Case, q: np.ndarray) -> bool:
    return bool(np.all(q >= case.tree.lower - 1e-9) and np.all(q <= case.tree.upper + 1e-9))


def run_ikpy(case: Case, targets) -> list[tuple[float, np.ndarray]]:
    run, zero = ikpy_solver(case), case.tree.zero_pose().q
    out = []
    for t in targets:
        start = clock()
        q = run(t[case.effectors[0]], zero)
        out.append((clock() - start, q))
    return out


def ikpy_tally(case: Case, runs, targets, tol: float) -> Tally:
    tally = Tally()
    for (seconds, q), t in zip(runs, targets):
        tally.add(seconds, worst_error(case, q, t), tol, inside(case, q))
    return tally


def warm_robopose(case: Case, paths, tol: float) -> Tally:
    tree, tally = case.tree, Tally()
    options = SolveOptions(tolerance=tol)
    for path in paths:
        pose = solve(tree, tree.zero_pose(), path[0], options).pose
        for t in path[1:]:
            start = clock()
            result = solve(tree, pose, t, options)
            elapsed = clock() - start
            pose = result.pose
            tally.add(elapsed, worst_error(case, pose, t), tol, tree.within_limits(pose))
    return tally


def warm_ikpy(case: Case, paths, tol: float) -> Tally:
    run, tally = ikpy_solver(case), Tally()
    for path in paths:
        q = run(path[0][case.effectors[0]], case.tree.zero_pose().q)
        for t in path[1:]:
            start = clock()
            q = run(t[case.effectors[0]], q)
            elapsed = clock() - start
            tally.add(elapsed, worst_error(case, q, t), tol, inside(case, q))
    return tally


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="60 targets and 3 short paths per case")
    parser.add_argument("--cases", default=",".join(CASES), help=f"comma-separated of {', '.join(CASES)}")
    parser.add_argument("--targets", type=int, help="targets per case (default 500, 60 with --quick)")
    parser.add_argument("--no-ikpy", action="store_true", help="skip the ikpy comparison")
    parser.add_argument(
        "--orderings", action="store_true",
        help="also time root-first and tip-first alone, and plain CCD (500 tip-first sweeps)",
    )
    parser.add_argument("--seed", type=int, default=2024)
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="wall", help="what a solve's time is")
    args = parser.parse_args(argv)
    global clock
    clock = CLOCKS[args.clock]
    names = [n.strip() for n in args.cases.split(",") if n.strip()]
    unknown = [n for n in names if n not in CASES]
    if unknown:
        parser.error(f"unknown case(s) {', '.join(unknown)}; cases: {', '.join(CASES)}")
    count = args.targets or (60 if args.quick else 500)
    paths, steps = (3, 40) if args.quick else (10, 100)
    variants = {"robopose": SolveOptions()}
    if args.orderings:
        variants["robopose root-first"] = SolveOptions(ordering=Ordering.ROOT_FIRST)
        variants["robopose tip-first"] = SolveOptions(ordering=Ordering.TIP_FIRST)
        variants["plain CCD"] = PLAIN
    for name in names:
        index = list(CASES).index(name)  # a case's targets do not depend on --cases
        case = CASES[name]
        tree = case.tree
        targets = random_targets(case, count, args.seed + index)
        load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
        print(
            f"{name}: {len(tree)} joints, reach {tree.reach:.3f} m, {count} targets from the zero pose"
            f" ({args.clock} clock; load average {load} on {os.cpu_count()} CPUs)"
        )
        use_ikpy = case.serial and not args.no_ikpy
        ikpy_runs = run_ikpy(case, targets) if use_ikpy else None
        for rel in TOLERANCES:
            tol = rel * tree.reach
            print(f" tol {rel:g} × reach = {tol:.3g} m")
            peer = ikpy_tally(case, ikpy_runs, targets, tol) if ikpy_runs is not None else None
            for label, options in variants.items():
                print(run_robopose(case, targets, tol, options).row(label, peer))
            if peer is not None:
                print(peer.row("ikpy (defaults)"))
        walk = smooth_paths(case, paths, steps, args.seed + 100 + index)
        for rel in TOLERANCES:
            tol = rel * tree.reach
            print(f" warm start, {paths} paths × {steps} steps, tol {rel:g} × reach")
            peer = warm_ikpy(case, walk, tol) if use_ikpy else None
            print(warm_robopose(case, walk, tol).row("robopose warm", peer))
            if peer is not None:
                print(peer.row("ikpy warm"))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
