"""Orientation benchmark: position + direction and position + orientation targets from real poses.

For every case, random in-limit configurations (seeded) give the targets: the effector's position
and its axis direction (the OpenMANIPULATOR-X's gripper, whose four joints reach any direction a
real pose has) or its whole orientation (the 6-DOF and the 5-DOF Koch arm). Each target is solved
from the zero pose at 1e-3 × reach and 1e-3 rad; success is checked with the model's own forward
kinematics, not the solver's word, and every result against the joint limits.

    python benchmarks/orientation_bench.py             # 500 targets per case
    python benchmarks/orientation_bench.py --quick     # 60
    python benchmarks/orientation_bench.py --clock cpu # this thread's CPU time
    python benchmarks/orientation_bench.py --backend python  # the Python attempts alone (default: both)

roboticstoolbox-python's C++ ``ETS.ik_LM`` is the anchor when it is installed, on the orientation
cases with the full mask (position and orientation, its tolerance ½|e|² below ½ (1e-3 × reach)²),
from the same zero pose, its chain built by ``ik_cases.rtb_ets`` and its frames checked against
robopose's first; a direction is no mask of its, so the direction case stands alone.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from robopose import load_arm
from robopose.model import Effector, Joint, JointTree, Pose
from robopose.solver import Aim, SolveOptions, solve
from robopose.solver.backend import compiled_installed, solver_backend
from robopose.solver.target import Target, target_at

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
CLOCKS = {"wall": time.perf_counter, "cpu": time.thread_time}


@dataclass(frozen=True)
class Case:
    name: str
    tree: JointTree
    effector: str
    aim: Aim


def omx() -> Case:
    """The bundled OpenMANIPULATOR-X, the gripper's approach axis (x of joint4) as its direction."""
    tree = load_arm(CONFIGS / "openmanipulator_x.yaml").tree
    effectors = [replace(e, axis=(1.0, 0.0, 0.0)) if e.name == "end_effector" else e for e in tree.effectors]
    return Case("omx direction", JointTree(tree.joints, effectors), "end_effector", Aim.DIRECTION)


def six() -> Case:
    """A 6-DOF arm with a spherical wrist (roll, pitch, roll), about the size of a ViperX 300."""
    x, y, z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    pi = math.pi
    joints = [
        Joint("waist", None, axis=z, origin_xyz=(0.0, 0.0, 0.08), lower=-math.pi, upper=math.pi),
        Joint("shoulder", "waist", axis=y, origin_xyz=(0.0, 0.0, 0.04), lower=-1.8, upper=1.8),
        Joint("elbow", "shoulder", axis=y, origin_xyz=(0.05, 0.0, 0.3), lower=-2.1, upper=1.6),
        Joint("forearm_roll", "elbow", axis=x, origin_xyz=(0.2, 0.0, 0.0), lower=-pi, upper=pi),
        Joint("wrist_angle", "forearm_roll", axis=y, origin_xyz=(0.1, 0.0, 0.0), lower=-1.8, upper=2.1),
        Joint("wrist_rotate", "wrist_angle", axis=x, origin_xyz=(0.07, 0.0, 0.0), lower=-pi, upper=pi),
    ]
    return Case("6-DOF orientation", JointTree(joints, [Effector("tool", "wrist_rotate", (0.04, 0.0, 0.0))]),
                "tool", Aim.ORIENTATION)


def koch() -> Case:
    """The bundled Koch v1.1 (5 DOF): its wrist's whole orientation, reachable from real poses."""
    return Case("koch orientation", load_arm(CONFIGS / "koch_v1_1.yaml").tree, "wrist", Aim.ORIENTATION)


def _angle(case: Case, reached: Target, target: Target) -> float:
    if case.aim is Aim.DIRECTION:
        assert reached.direction is not None and target.direction is not None
        return math.acos(min(1.0, float(np.dot(reached.direction, target.direction))))
    assert reached.rotation is not None and target.rotation is not None
    a, b = np.reshape(target.rotation, (3, 3)), np.reshape(reached.rotation, (3, 3))
    return math.acos(min(1.0, max(-1.0, (float(np.trace(a.T @ b)) - 1.0) / 2.0)))


def _rtb_row(case: Case, targets: list[Target], zero: Pose, tol: float, angle_tol: float, clock) -> str:
    """rtb's ``ik_LM`` on the same orientation targets from the same start, checked the same way."""
    from ik_cases import rtb_ets

    tree = case.tree
    ets, columns = rtb_ets(tree, case.effector)
    cols = list(columns)
    rng = np.random.default_rng(0)
    for _ in range(50):  # the same frames as robopose's, or no row
        q = tree.complete(rng.uniform(tree.lower, tree.upper))
        mine = target_at(tree, Pose(tree.names, q, tree=tree), case.effector, Aim.ORIENTATION)
        theirs = np.asarray(ets.eval(q[cols]))
        assert mine.rotation is not None
        if (np.abs(theirs[:3, 3] - mine.position).max() > 1e-9
                or np.abs(theirs[:3, :3] - np.reshape(mine.rotation, (3, 3))).max() > 1e-9):
            return "  rtb ik_LM: its chain's frames differ from robopose's, not timed"
    mask = np.ones(6)
    times, ok = [], 0
    for target in targets:
        assert target.rotation is not None
        goal = np.eye(4)
        goal[:3, :3], goal[:3, 3] = np.reshape(target.rotation, (3, 3)), target.position
        start = clock()
        solution = ets.ik_LM(goal, q0=zero.q[cols], mask=mask, tol=0.5 * tol * tol)
        times.append(clock() - start)
        q = zero.q.copy()
        q[cols] = solution.q if hasattr(solution, "q") else solution[0]
        reached = target_at(tree, Pose(tree.names, tree.complete(q), tree=tree), case.effector, case.aim)
        distance = float(np.linalg.norm(np.subtract(reached.position, target.position)))
        ok += distance <= tol and _angle(case, reached, target) <= angle_tol + 1e-12
    return (f"  {'rtb ik_LM (C++)':<29}           success {100.0 * ok / len(targets):6.2f}%  "
            f"median {1e3 * statistics.median(times):7.3f} ms")


def _robopose_row(case: Case, label: str, targets: list[Target], zero: Pose, options: SolveOptions,
                  clock) -> tuple[str, float]:
    """The row of solving every target on the backend in force, and its median [ms]."""
    tree = case.tree
    tol, angle_tol = options.tolerance_for(tree.reach), options.angle_tolerance
    times, ok, inside = [], 0, 0
    for target in targets:
        start = clock()
        result = solve(tree, zero, {case.effector: target}, options)
        times.append(clock() - start)
        reached = target_at(tree, result.pose, case.effector, case.aim)
        distance = float(np.linalg.norm(np.subtract(reached.position, target.position)))
        ok += distance <= tol and _angle(case, reached, target) <= angle_tol + 1e-12
        q = result.pose.q
        inside += bool(np.all(q >= tree.lower) and np.all(q <= tree.upper))
    times_ms = sorted(t * 1e3 for t in times)
    p95 = times_ms[min(len(times_ms) - 1, int(0.95 * len(times_ms)))]
    median = statistics.median(times_ms)
    count = len(targets)
    return (f"  {label:<29} {len(tree)} joints  success {100.0 * ok / count:6.2f}%  "
            f"median {median:7.3f} ms  p95 {p95:7.3f} ms  in limits {inside}/{count}"), median


def run(case: Case, count: int, seed: int, clock, rtb: bool, backends: tuple[str, ...]) -> str:
    """A row per backend, and rtb's on the orientation cases, with the ratios of the medians."""
    tree = case.tree
    rng = np.random.default_rng(seed)
    values = [tree.complete(rng.uniform(tree.lower, tree.upper)) for _ in range(count)]
    poses = [Pose(tree.names, q, tree=tree) for q in values]
    targets = [target_at(tree, pose, case.effector, case.aim) for pose in poses]
    zero = Pose(tree.names, tree.complete(np.clip(np.zeros(len(tree)), tree.lower, tree.upper)), tree=tree)
    options = SolveOptions(tolerance=1e-3 * tree.reach, angle_tolerance=1e-3)
    rows, medians = [], []
    for b in backends:
        label = case.name if len(backends) == 1 else f"{case.name} ({b})"
        with solver_backend(b):
            solve(tree, zero, {case.effector: targets[0]}, options)  # loads the compiled code
            row, median = _robopose_row(case, label, targets, zero, options, clock)
        rows.append(row)
        medians.append(median)
    if rtb and case.aim is Aim.ORIENTATION:
        tol = options.tolerance_for(tree.reach)
        peer = _rtb_row(case, targets, zero, tol, options.angle_tolerance, clock)
        if "median" in peer:
            theirs = float(peer.rsplit("median", 1)[1].split()[0])
            rows = [f"{row}  robopose/rtb median {m / theirs:5.2f}×" for row, m in zip(rows, medians)]
        rows.append(peer)
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="60 targets per case")
    parser.add_argument("--targets", type=int, default=None, help="targets per case (default 500)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="wall", help="what a solve's time is")
    parser.add_argument("--no-rtb", action="store_true", help="skip the roboticstoolbox-python rows")
    parser.add_argument("--backend", choices=("both", "compiled", "python"), default="both",
                        help="the solver backend(s) timed (both: compiled and Python, with numba installed)")
    args = parser.parse_args(argv)
    if args.backend == "both":
        backends = ("compiled", "python") if compiled_installed() else ("python",)
        if backends == ("python",):
            print("  (compiled rows skipped: numba is not installed; pip install '.[fast]')")
    else:
        backends = (args.backend,)
    count = args.targets or (60 if args.quick else 500)
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    print(f"{count} targets per case from the zero pose, tolerance 1e-3 x reach and 1e-3 rad "
          f"({args.clock} clock; load average {load} on {os.cpu_count()} CPUs)")
    try:
        import roboticstoolbox  # noqa: F401
        rtb = not args.no_rtb
    except ImportError:
        print("  (roboticstoolbox not installed: no same-run anchor)")
        rtb = False
    for make in (omx, six, koch):
        print(run(make(), count, args.seed, CLOCKS[args.clock], rtb, backends))
    return 0


if __name__ == "__main__":
    sys.exit(main())
