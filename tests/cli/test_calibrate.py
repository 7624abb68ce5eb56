"""``robopose calibrate`` in the terminal: the guided steps fed through standard input while
the simulated servos are turned by hand, the end of the input, and Ctrl+C in a child process
talking to the simulated bus through a pty."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import robopose.sim as sim
from robopose.cli.main import main
from robopose.config import load_arm
from robopose.drivers import ArmLink, DynamixelBus
from robopose.sim.pty_server import PtyServer
from tests.drivers.calibration_arms import ROOT, comment_lines, copy_config, truth_for

WAIT = 60.0  # [s] the most a step may take on a loaded machine before the test gives up


class Terminal:
    """Standard input and output of an in-process ``robopose`` run in a thread."""

    def __init__(self, monkeypatch) -> None:
        read_end, self.keys = os.pipe()
        monkeypatch.setattr(sys, "stdin", os.fdopen(read_end, "r"))
        self.text = ""
        self.changed = threading.Condition()
        terminal = self

        class Out:
            def write(self, s: str) -> int:
                with terminal.changed:
                    terminal.text += s
                    terminal.changed.notify_all()
                return len(s)

            def flush(self) -> None:
                pass

        monkeypatch.setattr(sys, "stdout", Out())

    def wait_for(self, words: str) -> None:
        with self.changed:
            assert self.changed.wait_for(lambda: words in self.text, timeout=WAIT), self.text

    def press_enter(self) -> None:
        os.write(self.keys, b"\n")

    def close_input(self) -> None:
        os.close(self.keys)


def _reads(sim_bus) -> threading.Semaphore:
    """Released once per Present Position read the simulated bus answers."""
    seen = threading.Semaphore(0)
    sim_bus.listeners.append(lambda t: seen.release())
    return seen


def _turn(sim_bus, truth, values, reads=None) -> None:
    """Pose joints by hand; with ``reads``, wait until the sampling loop has read them."""
    with sim_bus.lock:
        for joint, q in values.items():
            sim_bus[truth.specs[joint].id].turn_by_hand(truth.ticks(joint, q))
    if reads is not None:
        while reads.acquire(blocking=False):  # reads from before the turn do not count
            pass
        for _ in range(2 * len(truth.specs) + 2):
            assert reads.acquire(timeout=WAIT)


def _start(argv):
    result: dict[str, int] = {}
    thread = threading.Thread(target=lambda: result.setdefault("code", main(argv)), daemon=True)
    thread.start()
    return thread, result


def _uncalibrated(path):
    from robopose.config.config_edits import DELETE, set_config_values

    arm = load_arm(path)
    set_config_values(path, {("servos", s.joint, key): DELETE
                             for s in arm.servos for key in ("offset", "direction")})
    return load_arm(path)


@pytest.mark.parametrize("config", ["openmanipulator_x.yaml", "phantomx_pincher.yaml"])
def test_the_guided_steps_write_a_calibration_that_reads_back(config, tmp_path, monkeypatch):
    path = copy_config(config, tmp_path)
    arm = _uncalibrated(path)
    before = path.read_text()
    truth = truth_for(arm, seed=11)
    sim_bus = sim.SimBus.from_arm(arm)
    reads = _reads(sim_bus)
    term = Terminal(monkeypatch)
    with sim.registered(f"cli-calibrate-{config}", sim_bus) as url:
        thread, result = _start(["calibrate", str(path), "--port", url, "--margin", "1"])
        term.wait_for("put the arm in its zero pose and press Enter")
        _turn(sim_bus, truth, {s.joint: 0.0 for s in arm.servos})
        term.press_enter()
        term.wait_for("move each joint through its whole range")
        for spec in arm.servos:
            for q in truth.span(spec.joint):
                _turn(sim_bus, truth, {spec.joint: q}, reads)
        start = {s.joint: 0.1 * truth.span(s.joint)[0] for s in arm.servos}
        _turn(sim_bus, truth, start, reads)
        term.press_enter()
        term.wait_for("move each joint a little in its positive direction")
        assert "right-hand rule" in term.text
        nudged = {j: q + 0.2 for j, q in start.items() if arm.tree.joint(j).kind.value == "revolute"}
        _turn(sim_bus, truth, nudged)
        term.press_enter()
        thread.join(WAIT)
        assert result.get("code") == 0, term.text
        assert "wrote" in term.text and "Calibration:" in term.text
        assert comment_lines(path.read_text()) == comment_lines(before)
        calibrated = load_arm(path)
        link = ArmLink(calibrated, DynamixelBus(url, arm.bus.baudrate, arm.bus.protocol)).connect()
        try:
            read = dict(zip([s.joint for s in link.servos], link.read_present()))
        finally:
            link.close()
        for spec in calibrated.servos:
            pose = {**start, **nudged}
            tick = spec.servo_model.rad_per_tick / spec.ratio
            assert read[spec.joint] == pytest.approx(pose[spec.joint], abs=tick), spec.joint
            if spec.joint in nudged:
                assert spec.direction == truth.specs[spec.joint].direction


def test_the_end_of_the_input_writes_nothing_and_restores_torque(tmp_path, monkeypatch):
    path = copy_config("openmanipulator_x.yaml", tmp_path)
    before = path.read_text()
    arm = load_arm(path)
    sim_bus = sim.SimBus.from_arm(arm)
    sim_bus[14].set("Torque Enable", 1)
    term = Terminal(monkeypatch)
    with sim.registered("cli-calibrate-eof", sim_bus) as url:
        thread, result = _start(["calibrate", str(path), "--port", url])
        term.wait_for("zero pose")
        assert not sim_bus[14].torque
        term.close_input()
        thread.join(WAIT)
    assert result.get("code") == 130
    assert path.read_text() == before
    assert sim_bus[14].torque and not sim_bus[11].torque


@pytest.mark.parametrize("step", ["zero pose", "whole range", "positive direction"])
def test_ctrl_c_at_any_step_leaves_torque_as_it_was_and_writes_nothing(step, tmp_path):
    path = copy_config("openmanipulator_x.yaml", tmp_path)
    before = path.read_text()
    arm = load_arm(path)
    sim_bus = sim.SimBus.from_arm(arm, clock=sim.RealClock())
    truth = truth_for(arm, seed=2)
    with sim_bus.lock:
        sim_bus[12].set("Torque Enable", 1)
    with PtyServer(sim_bus, realtime=False) as server:
        child = subprocess.Popen(
            [sys.executable, "-m", "robopose", "calibrate", str(path), "--port", server.path],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
        assert child.stdin is not None and child.stdout is not None
        steps = ["zero pose", "whole range", "positive direction"]
        for name in steps[:steps.index(step) + 1]:
            line = ""
            while name not in line:
                line = child.stdout.readline()
                assert line, child.stderr.read() if child.stderr else ""
            if name != step:
                if name == "whole range":  # move every joint, or the step does not end
                    for spec in arm.servos:
                        for q in truth.span(spec.joint):
                            with sim_bus.lock:
                                sim_bus[spec.id].turn_by_hand(truth.ticks(spec.joint, q))
                            time.sleep(0.2)
                child.stdin.write("\n")
                child.stdin.flush()
        with sim_bus.lock:
            assert not sim_bus[12].torque  # released for the person
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=WAIT)
    assert child.returncode == 130, err
    assert "interrupted; torque as it was" in err and "Traceback" not in err
    assert path.read_text() == before
    assert sim_bus[12].torque and not sim_bus[11].torque


def test_adopt_and_clear_exclude_each_other(capsys):
    with pytest.raises(SystemExit):
        main(["calibrate", "x.yaml", "--port", "sim://none", "--adopt", "--clear"])
    assert "not allowed with argument" in capsys.readouterr().err


def test_a_margin_outside_0_to_45_degrees_is_refused(capsys):
    config = str(ROOT / "configs" / "openmanipulator_x.yaml")
    assert main(["calibrate", config, "--port", "sim://none", "--margin", "90"]) == 2
    assert "--margin 90: expected degrees in 0..45" in capsys.readouterr().err


def test_a_calibration_the_config_cannot_take_is_printed_not_written(tmp_path, capsys, monkeypatch):
    """A named pose outside the measured limits: the file stays, the values are on stderr."""
    from dataclasses import replace

    from robopose.cli import calibrate
    from robopose.drivers.calibration_frames import SpecChange

    path = copy_config("openmanipulator_x.yaml", tmp_path)
    before = path.read_text()
    arm = load_arm(path)
    spec = arm.servo("joint2")
    assert spec is not None
    narrow = SpecChange(spec, replace(spec, limits=(-0.5, 0.5)))  # home has joint2 at -1.05
    monkeypatch.setattr(calibrate, "_guided", lambda *a: [narrow])
    with sim.registered("cli-calibrate-refused", sim.SimBus.from_arm(arm)) as url:
        assert main(["calibrate", str(path), "--port", url]) == 2
    err = capsys.readouterr().err
    assert f"not written, {path} unchanged" in err and "poses.home.joint2" in err
    assert "servos.joint2.limits: [-0.5, 0.5]" in err
    assert path.read_text() == before
