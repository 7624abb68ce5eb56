"""``robopose record``: in process on the simulated bus in virtual time, and as a child in a
terminal (a pty) recording servos turned by hand on a simulated bus behind another pty — Enter,
Ctrl+C, and the cable pulled mid-recording."""

from __future__ import annotations

import math
import os
import pty
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

import robopose.sim as sim
from robopose.cli.main import main
from robopose.config import load_arm
from robopose.config.animation_file import load_animation
from robopose.drivers.units import joint_to_ticks
from robopose.sim.pty_server import PtyServer

ROOT = Path(__file__).resolve().parents[2]
OMX = ROOT / "configs" / "openmanipulator_x.yaml"
WAIT = 60.0  # [s] the most a step may take on a loaded machine before the test gives up


def test_a_virtual_recording_writes_an_animation_that_names_the_config(tmp_path, capsys):
    out = tmp_path / "taught.yaml"
    code = main(["record", str(OMX), "--virtual", "--duration", "1.5", "--out", str(out),
                 "--joints", "joint2,joint3", "--tolerance", "0.25"])
    printed = capsys.readouterr()
    assert code == 0, printed.err
    assert "released joint2, joint3 on simulated bus (virtual time)" in printed.out
    assert "recorded 1.50 s: 151 samples at 100 Hz (duration)" in printed.out
    assert "keys kept per joint: joint1 2, joint2 2, joint3 2, joint4 2, gripper 2" in printed.out
    assert "worst error: joint1 0.000°" in printed.out and f"wrote {out}" in printed.out
    arm = load_arm(OMX)
    animation = load_animation(out)
    assert animation.resolved_arm_path.resolve() == OMX.resolve()
    assert animation.duration == pytest.approx(1.5)
    rest = arm.named_pose("rest")
    assert np.abs(animation.sample(0.7).q - rest.q).max() < 0.002  # a tick of the rest pose


def test_bad_options_are_refused_before_anything_moves(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["record", str(OMX), "--virtual", "--out", str(tmp_path / "a.yaml"), "--tolerance", "0"])
    assert exit_.value.code == 2 and "positive number of degrees" in capsys.readouterr().err
    assert main(["record", str(OMX), "--virtual", "--out", str(tmp_path / "no" / "a.yaml")]) == 2
    assert "no such directory" in capsys.readouterr().err
    assert main(["record", str(OMX), "--virtual", "--duration", "0.1", "--joints", "elbow",
                 "--out", str(tmp_path / "a.yaml")]) == 2
    assert "elbow" in capsys.readouterr().err and not (tmp_path / "a.yaml").exists()


class Terminal:
    """``robopose record`` as a child process whose standard input and output are a pty."""

    def __init__(self, *argv: str) -> None:
        self.master, slave = pty.openpty()
        self.child = subprocess.Popen(
            [sys.executable, "-m", "robopose", "record", *argv], stdin=slave, stdout=slave,
            stderr=subprocess.PIPE, text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
        os.close(slave)
        self.text = ""

    def wait_for(self, words: str) -> None:
        end = time.monotonic() + WAIT
        while words not in self.text:
            assert time.monotonic() < end, self.text
            ready, _, _ = select.select([self.master], [], [], 0.2)
            if ready:
                try:
                    self.text += os.read(self.master, 4096).decode()
                except OSError:  # the child closed the terminal
                    assert words in self.text, self.text

    def finish(self) -> tuple[int, str]:
        _, err = self.child.communicate(timeout=WAIT)
        try:
            while select.select([self.master], [], [], 0.1)[0]:
                chunk = os.read(self.master, 4096)
                if not chunk:
                    break
                self.text += chunk.decode()
        except OSError:
            pass
        os.close(self.master)
        return self.child.returncode, err


def _hand(arm, sim_bus, joint: str, q: float) -> None:
    spec = arm.servo(joint)
    with sim_bus.lock:
        sim_bus[spec.id].turn_by_hand(joint_to_ticks(q, spec, spec.servo_model))


def _pose_by_hand(arm, sim_bus, moves: list[float]) -> None:
    """joint2 from where it is to each of ``moves`` [rad] in 0.4 s, resting 0.3 s at each."""
    start = arm.named_pose("rest")["joint2"]
    for goal in moves:
        for s in np.linspace(0.0, 1.0, 21)[1:]:
            _hand(arm, sim_bus, "joint2", start + (goal - start) * (3 * s**2 - 2 * s**3))
            time.sleep(0.02)
        time.sleep(0.3)
        start = goal


@pytest.fixture
def served():
    arm = load_arm(OMX)
    sim_bus = sim.SimBus.from_arm(arm, joint_values=arm.named_pose("rest").clip(arm.tree).as_dict(),
                                  clock=sim.RealClock())
    with PtyServer(sim_bus, realtime=False) as server:
        yield arm, sim_bus, server


def test_enter_ends_a_recording_by_hand_and_the_motion_comes_back(served, tmp_path):
    arm, sim_bus, server = served
    out = tmp_path / "by_hand.yaml"
    terminal = Terminal(str(OMX), "--port", server.path, "--out", str(out), "--joints", "joint2")
    terminal.wait_for("until Enter or Ctrl+C")
    with sim_bus.lock:
        assert not sim_bus[12].torque and sim_bus[11].torque  # joint2 limp, the others hold
    _pose_by_hand(arm, sim_bus, [-0.4, 0.3])
    os.write(terminal.master, b"\n")
    code, err = terminal.finish()
    assert code == 0, err + terminal.text
    assert "(stopped)" in terminal.text and f"wrote {out}" in terminal.text
    with sim_bus.lock:
        assert sim_bus[12].torque  # held where it was left (--end hold)
    animation = load_animation(out)
    _, q = animation.sample_uniform(100.0)
    joint2 = q[:, arm.tree.index("joint2")]
    slack = math.radians(0.5) + 0.002  # the tolerance and the servo's whole ticks
    assert np.count_nonzero(np.abs(joint2 + 0.4) <= slack) >= 20  # the rest at -0.4 (0.3 s)
    assert joint2[-1] == pytest.approx(0.3, abs=slack)
    keys = yaml.safe_load(out.read_text())["keyframes"]
    samples = int(terminal.text.split(" samples at ")[0].rsplit(" ", 1)[1])
    # the hand turns the horn in 40 steps of up to 4°, each a corner the keys may follow; how
    # many samples a step spans depends on how fast this machine runs the recorder
    joint2_keys = sum("joint2" in k["pose"] for k in keys)
    assert 4 <= joint2_keys <= 2 * 40 + 2 and joint2_keys < samples
    assert sum("joint1" in k["pose"] for k in keys) == 2


def test_ctrl_c_ends_the_recording_normally(served, tmp_path):
    arm, sim_bus, server = served
    out = tmp_path / "interrupted.yaml"
    terminal = Terminal(str(OMX), "--port", server.path, "--out", str(out))
    terminal.wait_for("until Enter or Ctrl+C")
    _pose_by_hand(arm, sim_bus, [-0.2])
    terminal.child.send_signal(signal.SIGINT)
    code, err = terminal.finish()
    assert code == 0, err + terminal.text
    assert "(interrupted)" in terminal.text and "Traceback" not in err
    assert load_animation(out).duration > 0.5
    with sim_bus.lock:
        assert all(s.torque for s in sim_bus.servos)  # held where they were left


def test_a_cable_pulled_mid_recording_keeps_what_was_recorded_and_exits_1(served, tmp_path):
    arm, sim_bus, server = served
    out = tmp_path / "cut.yaml"
    terminal = Terminal(str(OMX), "--port", server.path, "--out", str(out))
    terminal.wait_for("until Enter or Ctrl+C")
    _pose_by_hand(arm, sim_bus, [-0.5])
    server.stop()  # the adapter is gone
    code, err = terminal.finish()
    assert code == 1, err + terminal.text
    lines = [line for line in err.splitlines() if line.startswith("robopose record:")]
    assert len(lines) == 1 and f"port '{server.path}' lost" in lines[0], err
    assert f"recorded before it in {out}" in lines[0] and "Traceback" not in err
    assert "(port lost)" in terminal.text
    animation = load_animation(out)
    assert animation.duration > 0.5
    assert animation.sample(animation.duration)["joint2"] == pytest.approx(-0.5, abs=0.011)
