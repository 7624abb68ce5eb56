"""The compiled attempts take the Python attempts' steps: the same poses, iteration counts and
verdicts, on every kind of arm and target; and the backend is chosen as documented."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robopose.errors import OptionError
from robopose.model import Pose, forward
from robopose.solver import Aim, CollisionAvoidance, Ordering, SolveOptions, Target, solve
from robopose.solver import backend as backends
from robopose.solver.backend import Backend, solver_backend, use_backend
from robopose.solver.kernel import kernel_for
from robopose.solver.problem import Problem
from robopose.solver.target import target_at
from tests.model.mimic_arms import coupled_finger, gripper_arm

numba = pytest.importorskip("numba", reason="the compiled path needs numba (pip install '.[fast]')")

from robopose.solver import compiled  # noqa: E402  (imports numba)

ONE_POINT = {"planar3": "tip", "omx": "end_effector", "scara": "tool", "skew": "tip"}
ALL = {"planar3": ("tip",), "omx": ("end_effector", "gripper"), "figure": ("head", "l_hand", "r_hand"),
       "scara": ("tool",), "skew": ("tip", "mid")}


def errors_by_fk(tree, pose, targets):
    points = forward(tree, pose)
    return {n: float(np.linalg.norm(points[n] - np.asarray(t))) for n, t in targets.items()}


DEFAULTS = SolveOptions()


def both(tree, start: Pose, targets, options: SolveOptions = DEFAULTS):
    with solver_backend("python"):
        slow = solve(tree, start, targets, options)
    with solver_backend("compiled"):
        fast = solve(tree, start, targets, options)
    return slow, fast


def alike(slow, fast, atol: float = 1e-12) -> None:
    """The same search: counts and verdicts equal, poses and errors equal to rounding."""
    counts = (slow.iterations, slow.restarts, slow.converged)
    assert (fast.iterations, fast.restarts, fast.converged) == counts
    np.testing.assert_allclose(fast.pose.q, slow.pose.q, rtol=0, atol=atol)
    for name, error in slow.errors.items():
        assert fast.errors[name] == pytest.approx(error, rel=1e-9, abs=1e-12)
    assert fast.missed == slow.missed


@pytest.mark.parametrize("name", sorted(ONE_POINT))
@settings(max_examples=30)
@given(seed=st.integers(0, 2**31 - 1), scale=st.sampled_from([0.4, 1.0, 1.6]),
       tol=st.sampled_from([1e-3, 1e-6]))
def test_one_point_targets_take_the_same_steps(arms, draw, name, seed, scale, tol):
    """Reachable targets from zero, and targets the limits or the reach keep from (restarts,
    giving up on the same closest pose)."""
    tree = arms[name]
    effector = ONE_POINT[name]
    goal = forward(tree, draw(tree, seed))[effector] * scale
    slow, fast = both(tree, tree.zero_pose(), {effector: goal}, SolveOptions(tolerance=tol * tree.reach))
    alike(slow, fast)
    assert tree.within_limits(fast.pose)


@pytest.mark.parametrize("name", sorted(ONE_POINT))
@settings(max_examples=20)
@given(seed=st.integers(0, 2**31 - 1))
def test_a_warm_start_and_every_ordering_take_the_same_steps(arms, draw, name, seed):
    tree = arms[name]
    effector = ONE_POINT[name]
    q = draw(tree, seed)
    start = tree.clip(q + 0.02)
    goal = {effector: forward(tree, q)[effector]}
    for ordering in Ordering:
        alike(*both(tree, tree.zero_pose().with_q(start), goal, SolveOptions(ordering=ordering)))
    plain = SolveOptions(ordering=Ordering.TIP_FIRST, polish=False, restarts=0, iterations_per_attempt=200)
    alike(*both(tree, tree.zero_pose(), goal, plain))


@pytest.mark.parametrize("name", sorted(ALL))
@settings(max_examples=20)
@given(seed=st.integers(0, 2**31 - 1))
def test_several_targets_are_reached_as_by_the_python_path(arms, draw, name, seed):
    """Several targets reachable by construction: the systems larger than 3×3 are factorised
    differently (Cholesky for numpy's LU), so the search is the same only to rounding, which a
    redundant arm's null space lets grow; both reach every target, inside the limits."""
    tree = arms[name]
    points = forward(tree, draw(tree, seed))
    targets = {e: points[e] for e in ALL[name]}
    slow, fast = both(tree, tree.zero_pose(), targets)
    assert fast.converged and slow.converged
    assert tree.within_limits(fast.pose)
    tol = SolveOptions().tolerance_for(tree.reach)
    assert max(errors_by_fk(tree, fast.pose, targets).values()) <= tol * (1 + 1e-6)


@settings(max_examples=30)
@given(seed=st.integers(0, 2**31 - 1), full=st.booleans())
def test_direction_and_orientation_targets_are_reached(arms, draw, seed, full):
    """A target made from a real pose, asking for the effector's frame or its axis."""
    tree = arms["skew"]
    q = draw(tree, seed)
    target = target_at(tree, tree.zero_pose().with_q(q), "tip", Aim.ORIENTATION if full else Aim.DIRECTION)
    slow, fast = both(tree, tree.zero_pose(), {"tip": target})
    assert fast.converged == slow.converged
    assert fast.angle_errors.keys() == slow.angle_errors.keys()
    if fast.converged:
        assert fast.angle_errors["tip"] <= SolveOptions().angle_tolerance


def test_a_direction_out_of_reach_is_the_same_compromise(arms):
    tree = arms["omx"]
    target = Target((0.2, 0.1, 0.1), direction=(0.0, 1.0, 0.0))
    slow, fast = both(tree, tree.zero_pose(), {"end_effector": target})
    alike(slow, fast, atol=1e-9)
    assert not fast.converged and fast.missed


def test_mimic_followers_follow_and_a_carrying_group_runs_in_python():
    tree = gripper_arm()
    goal = forward(tree, tree.complete(np.array([0.4, 0.3, 0.02, 0.0])))
    kernel = kernel_for(tree)
    for effector in ("left_tip", "right_tip"):  # the right finger's group carries its target
        slow, fast = both(tree, tree.zero_pose(), {effector: goal[effector]})
        alike(slow, fast)
        assert np.array_equal(tree.complete(fast.pose.q), fast.pose.q)
    assert compiled.handles(Problem(tree, kernel, {"left_tip": goal["left_tip"]}))
    assert not compiled.handles(Problem(tree, kernel, {"right_tip": goal["right_tip"]}))
    finger = coupled_finger()
    tip = forward(finger, finger.complete(np.array([0.3, 0.5, 0.0, 0.0])))["tip"]
    alike(*both(finger, finger.zero_pose(), {"tip": tip}))


class FarAway:
    """A collision checker whose pairs are always 1 m apart."""

    def clearance(self, q) -> float:
        return 1.0

    def collides(self, q, margin: float) -> bool:
        return margin >= 1.0


def test_collision_avoidance_runs_in_python(arms):
    tree = arms["planar3"]
    avoid = CollisionAvoidance(FarAway(), margin=0.1)  # type: ignore[arg-type]
    options = SolveOptions(avoid_collisions=avoid)
    slow, fast = both(tree, tree.zero_pose(), {"tip": (0.3, 0.3, 0.0)}, options)
    alike(slow, fast)
    assert fast.clearance == slow.clearance == 1.0


def test_problem_arrays_are_kept_per_shape_and_take_the_new_points(arms):
    tree = arms["omx"]
    kernel = kernel_for(tree)
    first = compiled.CompiledProblem(kernel, Problem(tree, kernel, {"end_effector": (0.2, 0.0, 0.1)}))
    second = compiled.CompiledProblem(kernel, Problem(tree, kernel, {"end_effector": (0.1, 0.1, 0.2)}))
    assert second.layout is first.layout
    assert second.data[0] is first.data[0]  # the anchors, made once
    np.testing.assert_array_equal(second.data[4], [[0.1, 0.1, 0.2]])
    weighted = compiled.CompiledProblem(kernel, Problem(tree, kernel, {"end_effector": (0.1, 0.1, 0.2)},
                                                        {"end_effector": 2.0}))
    np.testing.assert_array_equal(weighted.data[5], [2.0])


def test_the_backend_is_chosen_by_call_then_environment_then_auto(monkeypatch):
    monkeypatch.delenv(backends.ENVIRONMENT, raising=False)
    with solver_backend(None):
        assert backends.chosen() is Backend.AUTO
        assert backends.active() is Backend.COMPILED  # numba is installed here
        monkeypatch.setenv(backends.ENVIRONMENT, "Python")
        use_backend(None)  # the environment is read again at the next solve
        assert backends.active() is Backend.PYTHON and backends.compiled() is None
        with solver_backend("compiled"):
            assert backends.compiled() is compiled
        monkeypatch.setenv(backends.ENVIRONMENT, "fortran")
        use_backend(None)
        with pytest.raises(OptionError, match="python, compiled or auto"):
            backends.chosen()
    with pytest.raises(OptionError, match="python, compiled or auto"):
        use_backend("fast")


def test_compiled_without_numba_says_what_to_install(monkeypatch):
    monkeypatch.setattr(backends, "compiled_installed", lambda: False)
    with solver_backend("auto"):
        assert backends.active() is Backend.PYTHON
    with solver_backend("compiled"), pytest.raises(OptionError, match=r"pip install 'robopose\[fast\]'"):
        solve_omx_once()


def solve_omx_once():
    from tests.solver.conftest import omx

    tree = omx()
    return solve(tree, tree.zero_pose(), {"end_effector": (0.2, 0.0, 0.1)})


def test_results_are_the_same_type_whichever_backend(arms):
    tree = arms["omx"]
    slow, fast = both(tree, tree.zero_pose(), {"end_effector": (0.2, 0.05, 0.15)})
    assert type(fast.pose) is type(slow.pose)
    assert all(isinstance(v, float) for v in fast.errors.values())
    assert isinstance(fast.total_error, float) and math.isfinite(fast.total_error)


def test_choosing_the_backend_again_does_not_load_it_again(monkeypatch):
    """A choice made per solve (a benchmark alternating the backends) costs no warm-up each time."""
    calls = []
    monkeypatch.setattr(compiled, "warm_up", lambda: calls.append(1))
    monkeypatch.setattr(backends, "_loaded", None)
    for _ in range(5):
        with solver_backend("compiled"):
            solve_omx_once()
        with solver_backend("python"):
            solve_omx_once()
    assert calls == [1]


def test_warm_up_loads_the_compiled_attempts_before_the_first_solve():
    from robopose.solver.compiled.attempt import attempt

    with solver_backend("python"):
        assert backends.warm_up() is Backend.PYTHON
    with solver_backend("compiled"):
        assert backends.warm_up() is Backend.COMPILED
    assert attempt.signatures  # loaded (from numba's cache, or compiled) for the types every solve passes


@pytest.mark.parametrize("name", sorted(ALL))
@settings(max_examples=20)
@given(seed=st.integers(0, 2**31 - 1), root_first=st.booleans(), aim=st.sampled_from(list(Aim)))
def test_a_compiled_sweep_is_the_python_sweep(arms, draw, name, seed, root_first, aim):
    """Every target of the arm, each with a direction or a whole orientation or neither: the
    sweeps have no linear solve, so the same floats in the same order."""
    from robopose.solver.ccd import sweep_root_first, sweep_tip_first
    from robopose.solver.compiled.sweeps import sweep

    tree = arms[name]
    pose = tree.zero_pose().with_q(draw(tree, seed))
    targets = {e: target_at(tree, pose, e, aim) for e in ALL[name]}
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, targets)
    if not compiled.handles(problem):
        return
    start = tree.clip(draw(tree, seed + 1)).tolist()
    q = list(start)
    e = (sweep_root_first if root_first else sweep_tip_first)(kernel, problem, q)
    fast = compiled.CompiledProblem(kernel, problem)
    values = np.array(start)
    n = len(start)
    sweep(fast.kernel, fast.layout, fast.data, values, root_first, np.empty((n, 9)), np.empty((n, 3)),
          np.empty((n, 3)), fast.e)
    np.testing.assert_allclose(values, q, rtol=0, atol=1e-13)
    np.testing.assert_allclose(fast.e, np.array(e), rtol=0, atol=1e-13)


@pytest.mark.parametrize("name", sorted(ONE_POINT))
@settings(max_examples=20)
@given(seed=st.integers(0, 2**31 - 1), scale=st.sampled_from([0.3, 1.0, 1.5]))
def test_the_compiled_polish_is_the_python_polish(arms, draw, name, seed, scale):
    """One point target (three rows: no numpy in the Python polish): the same steps."""
    from robopose.solver.compiled.attempt import attempt
    from robopose.solver.polish import polish

    tree = arms[name]
    effector = ONE_POINT[name]
    goal = forward(tree, draw(tree, seed))[effector] * scale
    kernel = kernel_for(tree)
    problem = Problem(tree, kernel, {effector: goal})
    start = tree.clip(draw(tree, seed + 1)).tolist()
    tol = 1e-9 * tree.reach
    q = list(start)
    cost, worst, steps, e = polish(kernel, problem, q, tol, 30)
    fast = compiled.CompiledProblem(kernel, problem)
    values = np.array(start)
    used, cost2, worst2 = attempt(fast.kernel, fast.layout, fast.data, values, False, False, True, 2, 30, 100,
                                  tol, fast.e)
    assert used == steps
    np.testing.assert_allclose(values, q, rtol=0, atol=1e-12)
    assert cost2 == pytest.approx(cost, rel=1e-9, abs=1e-300)
    assert worst2 == pytest.approx(worst, rel=1e-9, abs=1e-300)
    np.testing.assert_allclose(fast.e, np.array(e), rtol=0, atol=1e-12)


@pytest.mark.parametrize("failure", [ImportError("Numba needs NumPy 2.3 or less"),
                                     RuntimeError("cannot cache function 'attempt': no locator available")])
def test_a_numba_that_does_not_load_falls_back_to_python_or_says_why(monkeypatch, failure):
    """numba built for another numpy, or no cache it can write: auto warns once and solves in
    Python; compiled refuses with the reason."""
    def broken(name):
        raise failure

    monkeypatch.setattr(backends.importlib, "import_module", broken)
    monkeypatch.setattr(backends, "_loaded", None)  # as in a fresh process
    with solver_backend("auto"):
        with pytest.warns(RuntimeWarning, match="did not load.*solving in Python"):
            result = solve_omx_once()
        assert result.converged
        assert backends.active() is Backend.PYTHON and backends.compiled() is None
    with solver_backend("compiled"), pytest.raises(OptionError, match=str(failure)):
        solve_omx_once()  # the first failure, kept: not tried again
    with solver_backend("auto"), warnings.catch_warnings(record=True) as again:
        warnings.simplefilter("always")
        assert backends.active() is Backend.PYTHON
    assert [w.category for w in again] == [RuntimeWarning]


def test_a_compiled_attempt_that_fails_to_compile_falls_back_too(monkeypatch):
    def refuses() -> None:
        raise numba.core.errors.TypingError("an argument of a type this numba does not know")

    monkeypatch.setattr(compiled, "warm_up", refuses)
    monkeypatch.setattr(backends, "_loaded", None)
    with solver_backend("auto"), pytest.warns(RuntimeWarning, match="TypingError"):
        assert backends.warm_up() is Backend.PYTHON


CALLEE = "from numba import njit\n\n\n@njit(cache=True)\ndef callee(x):\n    return x + {step}\n"
CALLER = ("from numba import njit\n\nfrom stamped.callee import callee\n\n\n@njit(cache=True)\n"
          "def caller(x):\n    return 2.0 * callee(x)\n")
RUN = """\
import sys
from pathlib import Path
from robopose.solver.compiled import cache
here = Path(sys.argv[1])
cache.SOURCES = (here / "stamped" / "callee.py", here / "stamped" / "caller.py")
cache.install()
sys.path.insert(0, str(here))
from stamped.caller import caller
print(caller(1.0), type(caller._cache._impl._locator).__name__)
"""


def test_a_change_to_a_callee_s_file_recompiles_its_callers(tmp_path):
    """numba alone would keep the caller's cached code, the old callee inside it; keyed to all
    the sources, the caller is compiled again. Fresh processes, as two runs of a program are."""
    import subprocess
    import sys

    package = tmp_path / "stamped"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "caller.py").write_text(CALLER)
    script = tmp_path / "run.py"
    script.write_text(RUN)

    def run(step: float) -> list[str]:
        (package / "callee.py").write_text(CALLEE.format(step=step))
        done = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True,
                              check=True, timeout=120)
        return done.stdout.split()

    assert run(1.0) == ["4.0", "SolverInTreeCacheLocator"]
    assert run(1.0) == ["4.0", "SolverInTreeCacheLocator"]  # from the cache
    assert run(100.0) == ["202.0", "SolverInTreeCacheLocator"]  # the caller's file is unchanged


COMPILED_MODULES = ("attempt", "forward", "polish", "sweeps")  # those that define compiled functions


def _compiled_module(name: str):
    import importlib

    return importlib.import_module(f"robopose.solver.compiled.{name}")


def test_every_compiled_function_is_cached_under_the_sources_digest():
    from robopose.solver.compiled import cache

    assert len(cache.sources_digest()) == 32
    seen = 0
    for module in map(_compiled_module, COMPILED_MODULES):
        for name in dir(module):
            value = getattr(module, name)
            if isinstance(value, numba.core.registry.CPUDispatcher):
                assert type(value._cache._impl._locator).__name__.startswith("Solver"), name
                seen += 1
    assert seen >= 20


def test_every_module_the_compiled_code_imports_is_among_the_cache_s_sources():
    """numba freezes what a compiled function reads (functions compiled from them, constants)
    into its machine code: a change to any of those files must recompile it."""
    import ast
    from pathlib import Path

    from robopose.solver.compiled import cache

    sources = {p.resolve() for p in cache.SOURCES}
    root = Path(cache.__file__).resolve().parents[3]
    for module in map(_compiled_module, COMPILED_MODULES):
        for node in ast.walk(ast.parse(Path(module.__file__).read_text())):
            if not (isinstance(node, ast.ImportFrom) and (node.module or "").startswith("robopose")):
                continue
            for alias in node.names:  # a module imported by name, or a name from a module
                as_module = root / f"{node.module}.{alias.name}".replace(".", "/")
                path = as_module.with_suffix(".py")
                if not path.exists():
                    path = (root / node.module.replace(".", "/")).with_suffix(".py")
                assert path.resolve() in sources, (module.__name__, node.module, alias.name)


def test_warm_up_says_why_it_waits_only_when_loading_is_slow(monkeypatch):
    """A compile after installing takes half a minute: the editor tells its user; a load from
    the cache is quick and says nothing. Nothing here depends on how fast the machine is: the
    slow load lasts until the notice comes, and the quick one's timer is cancelled, not outrun."""
    import threading

    told = threading.Event()

    def compiling() -> None:  # until the user has been told
        assert told.wait(60)

    monkeypatch.setattr(compiled, "warm_up", compiling)
    monkeypatch.setattr(backends, "_loaded", None)
    with solver_backend("compiled"):
        assert backends.warm_up(told.set, after=0.01) is Backend.COMPILED
    late = []
    with solver_backend("compiled"):  # loaded now
        assert backends.warm_up(lambda: late.append(1), after=30.0) is Backend.COMPILED
    for timer in [t for t in threading.enumerate() if isinstance(t, threading.Timer)]:
        timer.join(10)  # a cancelled timer ends at once; one still waiting would not
        assert not timer.is_alive()
    assert late == []
