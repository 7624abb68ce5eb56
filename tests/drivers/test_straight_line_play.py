"""Straight-line segments played on sim:// in virtual time: the player's invariants hold, the
goals streamed put the effector on the line, and the measured arm stays near it."""

from __future__ import annotations

import numpy as np
import pytest

from robopose.cli.main import main
from robopose.config.animation_file import load_animation
from robopose.drivers import Phase, PlayOptions, Streamer, StreamOptions, play
from robopose.model.kinematics import forward
from tests.helpers import CONFIGS, ROOT

RATE = 100.0
EXAMPLE = ROOT / "examples" / "omx_line.yaml"
# Tick rounding alone: one XM430 tick (2π/4096 rad) on each of four joints, up to 0.3 m out
# (measured: 0.30 mm worst over the example's five lines).
GOAL_ROUNDING = 1.5e-3  # [m]
# What the simulated servos' tracking allows off the line (measured: 0.48 mm worst, on the
# 226 mm line across; along the line the arm lags its target by up to 2.1 mm).
TRACKING = 1.5e-3  # [m]


class Recorder:
    """Per tick: the phase, the time into it [s], the goals [ticks] and the measured pose."""

    def __init__(self, sim_bus, link) -> None:
        self.sim_bus, self.link = sim_bus, link
        self.rows: list[tuple] = []

    def __call__(self, progress) -> None:
        goals = [self.sim_bus[i].get("Goal Position") for i in self.link.ids]
        self.rows.append((progress.phase, progress.time, goals, progress.measured.q.copy()))


def _off_line(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point from the segment a–b [m]."""
    u = np.clip((points - a) @ (b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return np.linalg.norm(points - (a + u[:, None] * (b - a)), axis=1)


@pytest.fixture(scope="module")
def run(omx):
    """The example played once on a fresh simulated OpenMANIPULATOR-X."""
    from robopose.drivers import ArmLink, DynamixelBus
    from robopose.sim import BusTime, SimBus, registered

    animation = load_animation(EXAMPLE, omx)
    bus = SimBus.from_arm(omx)
    with registered("straight-line-play", bus) as url:
        link = ArmLink(omx, DynamixelBus(url, omx.bus.baudrate, omx.bus.protocol, retries=2,
                                         latency_timer_ms=0.5)).connect()
        try:
            rec = Recorder(bus, link)
            report = play(Streamer(link, StreamOptions(rate_hz=RATE), BusTime(bus)), animation,
                          PlayOptions(transition_speed=1.0), on_progress=rec)
        finally:
            link.close()
    return animation, link, report, rec


def test_the_run_keeps_the_players_invariants(run):
    animation, link, report, rec = run
    assert report.ok and not report.interrupted, report.fault
    assert dict(report.phases)[Phase.ANIMATION] == pytest.approx(animation.duration, abs=0.02)
    goals = np.array([g for _, _, g, _ in rec.rows], dtype=float)
    assert np.all(goals >= link.tick_low) and np.all(goals <= link.tick_high)
    cap_ticks = link.velocity_caps() / RATE / link.joint_per_tick
    assert np.all(np.abs(np.diff(goals, axis=0)) <= cap_ticks + 1.0)
    assert report.stream.clamps.total == 0  # the pre-flight's motion, not one the guard cut


def _segments(animation):
    tree, tl = animation.tree, animation.timeline
    for segment, path in animation.paths.items():
        t0, t1 = tl[segment].departure, tl[segment + 1].time
        a, b = (forward(tree, tl.sample(t))[path.effector] for t in (t0, t1))
        yield t0, t1, a, b, path.effector


def test_the_streamed_goals_and_the_measured_arm_follow_the_lines(run, omx):
    animation, link, _, rec = run
    tree = omx.tree
    rows = [r for r in rec.rows if r[0] is Phase.ANIMATION]
    times = np.array([t for _, t, _, _ in rows])
    worst_goal = worst_measured = 0.0
    for t0, t1, a, b, effector in _segments(animation):
        inside = [i for i, t in enumerate(times) if t0 <= t <= t1]
        assert len(inside) >= 0.95 * (t1 - t0) * RATE
        q = np.tile(animation.sample(t0).q, (len(inside), 1))
        q[:, link.indices] = link.to_joint(np.array([rows[i][2] for i in inside], dtype=float))
        goal_points = np.array([forward(tree, tree.complete(row))[effector] for row in q])
        measured = np.array([forward(tree, rows[i][3])[effector] for i in inside])
        worst_goal = max(worst_goal, float(_off_line(goal_points, a, b).max()))
        worst_measured = max(worst_measured, float(_off_line(measured, a, b).max()))
    assert worst_goal <= GOAL_ROUNDING
    assert worst_measured <= TRACKING


def test_robopose_play_runs_the_example_on_the_simulated_bus(capsys):
    config = str(CONFIGS / "openmanipulator_x.yaml")
    assert main(["play", config, str(EXAMPLE), "--virtual", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("pre-flight: ok") and "ok: played to the end" in out


# A gripper lowered in a straight line around a thin post (a 10 mm cube of keep-out half way
# down the line, between the fingers); moved joint by joint between the same two keys, the
# wrist swings into it.
AROUND_THE_POST = """\
version: 2
arm: {arm}
poses:
  high: {{joint1: 0.0, joint2: -0.37, joint3: -0.13, joint4: -0.75, gripper: 0.0}}
  low: {{joint1: 0.0, joint2: 0.43, joint3: 0.62, joint4: -1.17, gripper: 0.0}}
keyframes:
- time: 0.0
  pose: high
  interpolation: ease
{path}- time: 4.0
  pose: low
"""


def _arm_with_a_post(tmp_path, fraction: float = 0.5):
    from robopose.config import load_arm

    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    tree = arm.tree
    a, b = (forward(tree, arm.tree.pose(**pose).q)["end_effector"] for pose in (
        {"joint2": -0.37, "joint3": -0.13, "joint4": -0.75},
        {"joint2": 0.43, "joint3": 0.62, "joint4": -1.17}))
    x, _, z = a + fraction * (b - a)
    text = (CONFIGS / "openmanipulator_x.yaml").read_text().replace(
        "  floor: 0.0 ", f"  keep_out:\n    post: {{size: [0.01, 0.01, 0.01], xyz: [{x:.4f}, 0, {z:.4f}]}}"
        "\n  floor: 0.0 ", 1)
    config = tmp_path / "omx_post.yaml"
    config.write_text(text)
    return config


@pytest.mark.parametrize("line", [True, False])
def test_the_pre_run_collision_check_follows_the_line_as_played(tmp_path, capsys, line):
    config = _arm_with_a_post(tmp_path)
    path = "  path: {line: end_effector, turn: free}\n" if line else ""
    animation = tmp_path / "around_the_post.yaml"
    animation.write_text(AROUND_THE_POST.format(arm=config, path=path))
    code = main(["play", str(config), str(animation), "--virtual"])
    captured = capsys.readouterr()
    if line:  # between the fingers all the way down: clear, and played
        assert code == 0, captured.err
        assert "post" not in captured.err
    else:  # the joint-space path between the same keys: refused before anything moves
        assert code == 1
        assert "joint4" in captured.err and "post" in captured.err
