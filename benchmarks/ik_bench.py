"""Inverse-kinematics benchmark: robopose.solve and solve_many against roboticstoolbox-python's
C++ Levenberg–Marquardt (``ETS.ik_LM``) and ikpy on the same targets, same run.

For every case, random in-limit configurations (seeded) give reachable targets; each is solved
from the zero pose at tolerances 1e-3 and 1e-6 × the arm's reach. Success is checked with the
model's own forward kinematics, not the solver's word, and every result is checked against the
joint limits. The warm-start mode follows smooth paths (joint-space blends between random
configurations), each solve starting from the previous solution, as when dragging in the editor.
The batch section solves 1,000 OpenMANIPULATOR-X targets (configs/openmanipulator_x.yaml) in one
``solve_many`` call from the zero pose, and 1,000 samples of a straight line, each started from
the joint-space blend of the line's end poses, against rtb solving the same targets one by one.

    python benchmarks/ik_bench.py              # 500 targets per case, then the batch section
    python benchmarks/ik_bench.py --quick      # 60 targets, fewer paths
    python benchmarks/ik_bench.py --cases omx,tree --no-ikpy --no-rtb
    python benchmarks/ik_bench.py --batch-only # the batch section alone
    python benchmarks/ik_bench.py --clock cpu  # this thread's CPU time: steadier on a busy machine
    python benchmarks/ik_bench.py --backend python  # only the Python attempts (default: both)

Times are per solve call, wall clock by default. ``--clock cpu`` counts only the CPU time of the
calling thread, which leaves out time the process waits for a core others are using (it would
also leave out any helper threads ikpy's numpy started, in ikpy's favour). rtb's ETS is built
from the same joint tree (``ik_cases.rtb_ets``) and its forward kinematics must match robopose's
to 1e-9 m before it is timed; its tolerance is set so that its error measure ``½ |e|²`` below it
means a position error below the case's tolerance. robopose and rtb solve each target (and each
step of a path) in turn, so a change in the load of a shared machine reaches both and their
ratio stays steady. Without rtb or ikpy installed their rows are
skipped with a note (``pip install '.[bench]'`` installs both).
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

from ik_cases import CASES, CONFIGS, Case, check_rtb, ikpy_chain, rtb_ets

from robopose import load_arm
from robopose.model import JointTree, Pose, forward
from robopose.solver import Aim, Ordering, SolveOptions, solve, solve_many
from robopose.solver.backend import compiled_installed, solver_backend
from robopose.solver.target import target_at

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

    def row(self, label: str, peers: dict[str, Tally | None] | None = None) -> str:
        n = len(self.times)
        ms = np.array(self.times) * 1e3
        text = (
            f"  {label:<22} success {100.0 * self.ok / n:6.2f}%  median {np.median(ms):8.3f} ms"
            f"  p95 {np.percentile(ms, 95):8.3f} ms  in limits {self.in_limits}/{n}"
        )
        for name, peer in (peers or {}).items():
            if peer is None:
                continue
            if name == "ikpy":  # robopose is the faster: the ratio reads as a speed-up
                text += f"  ikpy/robopose median {peer.median / self.median:6.1f}×"
            else:
                text += f"  robopose/{name} median {self.median / peer.median:6.2f}×"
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


def rtb_available() -> bool:
    try:
        import roboticstoolbox  # noqa: F401
    except ImportError:
        return False
    return True


def rtb_solver(tree: JointTree, effector: str, tol: float) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """A function (target, start q) -> q using rtb's C++ ``ETS.ik_LM`` on the same chain, position
    only (mask 1,1,1,0,0,0), limits on, its default iteration and search limits."""
    ets, columns = rtb_ets(tree, effector)
    gap = check_rtb(tree, effector, ets, columns)
    if gap > 1e-9:
        raise SystemExit(f"rtb's ETS of {effector} differs from robopose's FK by {gap:.3g} m: not timed")
    cols = list(columns)
    goal = np.eye(4)
    mask = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])

    def run(target: np.ndarray, q0: np.ndarray) -> np.ndarray:
        goal[:3, 3] = target
        solution = ets.ik_LM(goal, q0=q0[cols], mask=mask, tol=0.5 * tol * tol)
        q = q0.copy()
        q[cols] = solution.q if hasattr(solution, "q") else solution[0]  # a tuple before rtb 1.5
        return q

    return run


def run_rtb(case: Case, targets, tol: float) -> Tally:
    run, zero, tally = rtb_solver(case.tree, case.effectors[0], tol), case.tree.zero_pose().q, Tally()
    for t in targets:
        start = clock()
        q = run(t[case.effectors[0]], zero)
        elapsed = clock() - start
        tally.add(elapsed, worst_error(case, q, t), tol, inside(case, q))
    return tally


def run_pair(case: Case, targets, tol: float, options: SolveOptions,
             backends: tuple[str, ...]) -> tuple[dict[str, Tally], Tally]:
    """robopose on each backend and rtb on the same targets, one target each in turn, so that a
    change in the machine's load reaches all: their ratios are then steadier than those of
    separate runs. Returns the tally per backend and rtb's."""
    tree, mine, theirs = case.tree, {b: Tally() for b in backends}, Tally()
    run, zero = rtb_solver(tree, case.effectors[0], tol), tree.zero_pose()
    options = replace(options, tolerance=tol)
    for t in targets:
        for b in backends:
            with solver_backend(b):
                start = clock()
                result = solve(tree, zero, t, options)
                elapsed = clock() - start
            mine[b].add(elapsed, worst_error(case, result.pose, t), tol, tree.within_limits(result.pose))
        start = clock()
        q = run(t[case.effectors[0]], zero.q)
        elapsed = clock() - start
        theirs.add(elapsed, worst_error(case, q, t), tol, inside(case, q))
    return mine, theirs


def warm_pair(case: Case, paths, tol: float, backends: tuple[str, ...]) -> tuple[dict[str, Tally], Tally]:
    """:func:`warm_robopose` on each backend and rtb along the same paths, a step of each in turn."""
    tree, mine, theirs = case.tree, {b: Tally() for b in backends}, Tally()
    run, options = rtb_solver(tree, case.effectors[0], tol), SolveOptions(tolerance=tol)
    for path in paths:
        poses = {}
        for b in backends:
            with solver_backend(b):
                poses[b] = solve(tree, tree.zero_pose(), path[0], options).pose
        q = run(path[0][case.effectors[0]], tree.zero_pose().q)
        for t in path[1:]:
            for b in backends:
                with solver_backend(b):
                    start = clock()
                    result = solve(tree, poses[b], t, options)
                    elapsed = clock() - start
                poses[b] = result.pose
                mine[b].add(elapsed, worst_error(case, result.pose, t), tol, tree.within_limits(result.pose))
            start = clock()
            q = run(t[case.effectors[0]], q)
            elapsed = clock() - start
            theirs.add(elapsed, worst_error(case, q, t), tol, inside(case, q))
    return mine, theirs


def backends_of(choice: str) -> tuple[str, ...]:
    """The solver backends to time: ``both`` is compiled and Python when numba is installed."""
    if choice == "both":
        return ("compiled", "python") if compiled_installed() else ("python",)
    return (choice,)


def label_of(backend: str, backends: tuple[str, ...], base: str = "robopose") -> str:
    return base if len(backends) == 1 else f"{base} {backend}"


def load_compiled(backends: tuple[str, ...]) -> None:
    """Load the compiled attempts before timing (numba's cache, or a compile on first use)."""
    if "compiled" in backends:
        tree = CASES["omx"].tree
        with solver_backend("compiled"):
            solve(tree, tree.zero_pose(), {"end_effector": (0.2, 0.0, 0.1)})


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


def ikpy_available() -> bool:
    try:
        import ikpy  # noqa: F401
    except ImportError:
        return False
    return True


#: The batch workload: OpenMANIPULATOR-X targets per call, and samples of the straight line.
BATCH_TARGETS = 1000
LINE_SAMPLES = 1000


def batch_times(tree: JointTree, start, targets: dict[str, np.ndarray], options: SolveOptions, repeats: int):
    """The result of ``solve_many`` and the median time [s] of ``repeats`` calls."""
    times, result = [], None
    for _ in range(repeats):
        begin = clock()
        result = solve_many(tree, start, targets, options)
        times.append(clock() - begin)
    assert result is not None
    return result, float(np.median(times))


def batch_check(tree: JointTree, result, targets: dict[str, np.ndarray], tol: float) -> tuple[float, int]:
    """Success [%] by robopose's own forward kinematics, and the number of poses inside the limits."""
    ok = inside = 0
    for i, q in enumerate(result.poses):
        points = forward(tree, q)
        ok += max(float(np.linalg.norm(points[e] - t[i])) for e, t in targets.items()) <= tol
        inside += bool(np.all(q >= tree.lower - 1e-9) and np.all(q <= tree.upper + 1e-9))
    return 100.0 * ok / len(result.poses), inside


def straight_line(tree: JointTree, samples: int, seed: int):
    """A line between the effector points of two random poses half a radian apart per joint, its
    ``samples`` points, and each sample's start: the joint-space blend of the two poses."""
    rng = np.random.default_rng(seed)
    a = tree.clip(rng.uniform(np.maximum(tree.lower, -2.0), np.minimum(tree.upper, 2.0)) * 0.5)
    b = tree.clip(a + rng.uniform(-0.5, 0.5, len(tree)))
    s = np.linspace(0.0, 1.0, samples)[:, None]
    pa, pb = forward(tree, a)["end_effector"], forward(tree, b)["end_effector"]
    return {"end_effector": pa + (pb - pa) * s}, tree.clip(a + (b - a) * s), float(np.linalg.norm(pb - pa))


def aimed_section(tree: JointTree, poses: np.ndarray, args) -> None:
    """The same poses as position + gripper-direction targets (the approach axis, x of joint4),
    in one solve_many call against solve one by one, at 1e-3 × reach and 1e-3 rad."""
    effectors = [replace(e, axis=(1.0, 0.0, 0.0)) if e.name == "end_effector" else e for e in tree.effectors]
    aimed = JointTree(tree.joints, effectors)
    made = [target_at(aimed, Pose(aimed.names, q, tree=aimed), "end_effector", Aim.DIRECTION) for q in poses]
    points = {"end_effector": np.array([t.position for t in made])}
    directions = {"end_effector": np.array([t.direction for t in made])}
    options = SolveOptions(tolerance=1e-3 * aimed.reach)
    times = []
    result = None
    for _ in range(args.repeats):
        begin = clock()
        result = solve_many(aimed, aimed.zero_pose(), points, options, directions=directions)
        times.append(clock() - begin)
    assert result is not None
    seconds = float(np.median(times))
    ok = 0
    for i, target in enumerate(made):
        reached = target_at(aimed, result.pose(i), "end_effector", Aim.DIRECTION)
        angle = float(np.arccos(np.clip(np.dot(reached.direction, target.direction), -1.0, 1.0)))
        gap = float(np.linalg.norm(np.subtract(reached.position, target.position)))
        ok += gap <= options.tolerance_for(aimed.reach) and angle <= options.angle_tolerance
    per = seconds / len(made)
    text = (f" position + gripper direction, tol 1e-3 × reach and 1e-3 rad: solve_many"
            f" {1e3 * seconds:7.2f} ms total, {1e3 * per:6.4f} ms per target,"
            f" success {100.0 * ok / len(made):6.2f}%")
    backends = backends_of(args.backend)
    for b in backends:
        single = []
        with solver_backend(b):
            for target in made:
                begin = clock()
                solve(aimed, aimed.zero_pose(), {"end_effector": target}, options)
                single.append(clock() - begin)
        median = float(np.median(single))
        text += (f"; {label_of(b, backends, 'solve')} one by one median {1e3 * median:6.4f} ms"
                 f" ({median / per:5.1f}× per target)")
    print(text)


def batch_section(args) -> None:
    """solve_many on the bundled OpenMANIPULATOR-X: random targets and a straight line, against
    solve one target at a time on each backend."""
    backends = backends_of(args.backend)
    load_compiled(backends)
    tree = load_arm(CONFIGS / "openmanipulator_x.yaml").tree
    count = BATCH_TARGETS
    rng = np.random.default_rng(args.seed + 500)
    poses = tree.clip(rng.uniform(tree.lower, tree.upper, (count, len(tree))))
    targets = {"end_effector": np.array([forward(tree, q)["end_effector"] for q in poses])}
    zero = tree.zero_pose()
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    use_rtb = not args.no_rtb and rtb_available()
    print(f"batch: configs/openmanipulator_x.yaml, {count} end_effector targets in one solve_many call from "
          f"the zero pose ({args.clock} clock, median of {args.repeats} calls; load average {load})")
    if not use_rtb:
        why = "--no-rtb" if args.no_rtb else "roboticstoolbox-python not installed"
        print(f"  (rtb rows skipped: {why})")
    case = Case("omx-config", tree, ("end_effector",), True)
    listed = [{"end_effector": p} for p in targets["end_effector"]]
    for rel in TOLERANCES:
        tol = rel * tree.reach
        result, seconds = batch_times(tree, zero, targets, SolveOptions(tolerance=tol), args.repeats)
        success, inside_count = batch_check(tree, result, targets, tol)
        per = seconds / count
        text = (f" tol {rel:g} × reach: solve_many {1e3 * seconds:7.2f} ms total, {1e3 * per:6.4f} ms"
                f" per target, success {success:6.2f}%, in limits {inside_count}/{count}")
        for b in backends:
            with solver_backend(b):
                single = run_robopose(case, listed, tol, SolveOptions(tolerance=tol))
            text += (f"; {label_of(b, backends, 'solve')} one by one median {1e3 * single.median:6.4f} ms"
                     f" ({single.median / per:5.1f}× per target)")
        print(text)
        if use_rtb:
            peer = run_rtb(case, listed, tol)
            print(f"   rtb ik_LM one by one: median {1e3 * peer.median:6.4f} ms,"
                  f" total {1e3 * sum(peer.times):7.2f} ms, success {100.0 * peer.ok / count:6.2f}%,"
                  f" in limits {peer.in_limits}/{count};"
                  f" solve_many per target / rtb median {per / peer.median:5.2f}×")
    aimed_section(tree, poses, args)
    line, starts, length = straight_line(tree, LINE_SAMPLES, args.seed + 600)
    print(f"batch: a straight line of {LINE_SAMPLES} samples ({1e3 * length:.0f} mm), each started from the "
          "joint-space blend of its end poses")
    for rel in TOLERANCES:
        tol = rel * tree.reach
        result, seconds = batch_times(tree, starts, line, SolveOptions(tolerance=tol), args.repeats)
        success, inside_count = batch_check(tree, result, line, tol)
        step = float(np.abs(np.diff(result.poses, axis=0)).max())
        text = (f" tol {rel:g} × reach: solve_many {1e3 * seconds:7.2f} ms total, success {success:6.2f}%,"
                f" in limits {inside_count}/{LINE_SAMPLES}, largest joint step between samples {step:.4f}")
        print(text)
        if use_rtb:
            run = rtb_solver(tree, "end_effector", tol)
            q = starts[0]
            begin = clock()
            for point in line["end_effector"]:
                q = run(point, q)
            total = clock() - begin
            print(f"   rtb ik_LM along the line, each from the previous solution: {1e3 * total:7.2f} ms"
                  f" total; solve_many / rtb {seconds / total:5.2f}×")
    sys.stdout.flush()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="60 targets and 3 short paths per case")
    parser.add_argument("--cases", default=",".join(CASES), help=f"comma-separated of {', '.join(CASES)}")
    parser.add_argument("--targets", type=int, help="targets per case (default 500, 60 with --quick)")
    parser.add_argument("--no-ikpy", action="store_true", help="skip the ikpy comparison")
    parser.add_argument("--no-rtb", action="store_true", help="skip the roboticstoolbox-python comparison")
    parser.add_argument("--no-batch", action="store_true", help="skip the solve_many section")
    parser.add_argument("--batch-only", action="store_true", help="only the solve_many section")
    parser.add_argument("--repeats", type=int, default=7, help="solve_many calls per batch row (median)")
    parser.add_argument(
        "--orderings", action="store_true",
        help="also time root-first and tip-first alone, and plain CCD (500 tip-first sweeps)",
    )
    parser.add_argument("--seed", type=int, default=2024)
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="wall", help="what a solve's time is")
    parser.add_argument("--backend", choices=("both", "compiled", "python"), default="both",
                        help="the solver backend(s) timed (both: compiled and Python, with numba installed)")
    args = parser.parse_args(argv)
    global clock
    clock = CLOCKS[args.clock]
    names = [] if args.batch_only else [n.strip() for n in args.cases.split(",") if n.strip()]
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
    have_ikpy, have_rtb = ikpy_available(), rtb_available()
    if names and not args.no_ikpy and not have_ikpy:
        print("(ikpy rows skipped: ikpy is not installed; pip install '.[bench]')")
    if names and not args.no_rtb and not have_rtb:
        print("(rtb rows skipped: roboticstoolbox-python is not installed; pip install '.[bench]')")
    backends = backends_of(args.backend)
    if args.backend == "both" and backends == ("python",):
        print("(compiled rows skipped: numba is not installed; pip install '.[fast]')")
    load_compiled(backends)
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
        use_ikpy = case.serial and not args.no_ikpy and have_ikpy
        use_rtb = case.serial and not args.no_rtb and have_rtb
        ikpy_runs = run_ikpy(case, targets) if use_ikpy else None
        for rel in TOLERANCES:
            tol = rel * tree.reach
            print(f" tol {rel:g} × reach = {tol:.3g} m")
            if use_rtb:
                mine, rtb = run_pair(case, targets, tol, variants["robopose"], backends)
            else:
                mine, rtb = {}, None
            peers = {
                "rtb": rtb,
                "ikpy": ikpy_tally(case, ikpy_runs, targets, tol) if ikpy_runs is not None else None,
            }
            for b in backends:  # timed beside rtb above when it runs
                with solver_backend(b):
                    tally = mine.get(b) or run_robopose(case, targets, tol, variants["robopose"])
                print(tally.row(label_of(b, backends), peers))
            for label, options in variants.items():
                if label != "robopose":
                    with solver_backend(backends[0]):
                        print(run_robopose(case, targets, tol, options).row(label, peers))
            if peers["rtb"] is not None:
                print(peers["rtb"].row("rtb ik_LM (C++)"))
            if peers["ikpy"] is not None:
                print(peers["ikpy"].row("ikpy (defaults)"))
        walk = smooth_paths(case, paths, steps, args.seed + 100 + index)
        for rel in TOLERANCES:
            tol = rel * tree.reach
            print(f" warm start, {paths} paths × {steps} steps, tol {rel:g} × reach")
            rtb_warm: Tally | None = None
            if use_rtb:
                walked, rtb_warm = warm_pair(case, walk, tol, backends)
            else:
                walked = {}
                for b in backends:
                    with solver_backend(b):
                        walked[b] = warm_robopose(case, walk, tol)
            peers = {"rtb": rtb_warm, "ikpy": warm_ikpy(case, walk, tol) if use_ikpy else None}
            for b in backends:
                print(walked[b].row(label_of(b, backends, "robopose warm"), peers))
            if peers["rtb"] is not None:
                print(peers["rtb"].row("rtb ik_LM warm"))
            if peers["ikpy"] is not None:
                print(peers["ikpy"].row("ikpy warm"))
        sys.stdout.flush()
    if not args.no_batch:
        batch_section(args)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
