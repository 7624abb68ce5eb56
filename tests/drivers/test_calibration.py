"""The guided calibration end to end on the simulated bus, servos turned by hand: the config
it writes measures back the poses it was calibrated in within a tick, on both protocols, and
keeps every comment of the file."""

from __future__ import annotations

import math

import pytest

from robopose.cli.calibrate import write_changes
from robopose.config import load_arm
from robopose.drivers import ArmLink, DynamixelBus
from robopose.drivers.calibration import CalibrationError, CalibrationSession, Step
from tests.drivers.calibration_arms import comment_lines, copy_config, truth_for

CONFIGS = {"omx": "openmanipulator_x.yaml", "pincher": "phantomx_pincher.yaml"}


def _uncalibrated(path):
    """Blank out the calibration the config has (as if nobody had measured it yet)."""
    from robopose.config.config_edits import DELETE, set_config_values

    arm = load_arm(path)
    values = {}
    for spec in arm.servos:
        values[("servos", spec.joint, "offset")] = DELETE
        values[("servos", spec.joint, "direction")] = DELETE
    set_config_values(path, values)
    return load_arm(path)


def _pose(sim_bus, truth, values):
    for joint, q in values.items():
        sim_bus[truth.specs[joint].id].turn_by_hand(truth.ticks(joint, q))


MARGIN = math.radians(1.0)


def _calibrate(arm, truth, sim_bus, url, margin=MARGIN):
    """Run every step as a person would, turning the simulated servos by hand."""
    session = CalibrationSession(arm, DynamixelBus(url, arm.bus.baudrate, arm.bus.protocol,
                                                   latency_timer_ms=0.5), margin)
    session.begin()
    zero = {s.joint: 0.0 for s in arm.servos}
    _pose(sim_bus, truth, zero)
    session.capture_zero()
    for spec in arm.servos:  # one joint after another, end to end
        lo, hi = truth.span(spec.joint)
        for q in (lo, (lo + hi) / 2, hi, 0.0):
            _pose(sim_bus, truth, {spec.joint: q})
            session.sample()
    ref = {s.joint: 0.2 * truth.span(s.joint)[0] for s in arm.servos}
    _pose(sim_bus, truth, ref)
    session.finish_range()
    nudged = {j: q + 0.1 * (truth.span(j)[1] - truth.span(j)[0]) for j, q in ref.items()}
    _pose(sim_bus, truth, nudged)
    session.capture_direction()
    changes = session.result()
    assert session.close() == []
    return changes, ref, nudged


@pytest.mark.parametrize("name", ["omx", "pincher"])
def test_calibration_measures_back_the_poses_it_was_calibrated_in(name, tmp_path, simbus):
    path = copy_config(CONFIGS[name], tmp_path)
    before = path.read_text()
    arm = _uncalibrated(path)
    truth = truth_for(arm, seed=7)
    sim_bus, url = simbus(arm)
    changes, ref, nudged = _calibrate(arm, truth, sim_bus, url)
    assert {c.joint: c.after.direction for c in changes} == {j: s.direction for j, s in truth.specs.items()}
    write_changes(path, changes)
    assert comment_lines(path.read_text()) == comment_lines(before)

    calibrated = load_arm(path)
    link = ArmLink(calibrated, DynamixelBus(url, arm.bus.baudrate, arm.bus.protocol,
                                            latency_timer_ms=0.5)).connect()
    try:
        ends = {s.joint: truth.span(s.joint) for s in arm.servos}
        for pose in ({j: 0.0 for j in ref}, ref, nudged, {j: lo for j, (lo, _) in ends.items()},
                     {j: hi for j, (_, hi) in ends.items()}):
            _pose(sim_bus, truth, pose)
            measured = dict(zip([s.joint for s in link.servos], link.read_present()))
            for s in link.servos:
                tick = s.model.rad_per_tick / s.spec.ratio
                assert measured[s.joint] == pytest.approx(pose[s.joint], abs=tick), s.joint
        for s in calibrated.servos:  # the sampled range, pulled in by the margin
            lo, hi = ends[s.joint]
            pull = math.radians(1.0) / s.ratio
            tick = s.servo_model.rad_per_tick / s.ratio  # the ends were read in whole ticks
            assert s.limits is not None
            assert s.limits[0] == pytest.approx(min(lo + pull, 0.0), abs=tick + 1e-4)
            assert s.limits[1] == pytest.approx(max(hi - pull, 0.0), abs=tick + 1e-4)
    finally:
        link.close()


def test_torque_comes_back_as_it_was_and_nothing_is_written_to_the_servos(omx, simbus):
    sim_bus, url = simbus(omx)
    sim_bus[12].set("Torque Enable", 1)
    writes = []
    sim_bus.listeners.append(lambda t: writes.append(t.request))
    session = CalibrationSession(omx, DynamixelBus(url, latency_timer_ms=0.5))
    session.begin()
    assert all(not sim_bus[s.id].torque for s in omx.servos)
    session.capture_zero()
    session.sample()
    session.close()  # an abort in the range step
    assert sim_bus[12].torque and not sim_bus[11].torque
    assert session.step is Step.CLOSED
    eeprom = [w for w in writes if len(w) > 9 and w[7] == 0x03 and int.from_bytes(w[8:10], "little") < 64]
    assert eeprom == []


def test_a_joint_not_moved_through_its_range_is_named_and_the_step_can_be_repeated(omx, simbus):
    sim_bus, url = simbus(omx)
    truth = truth_for(omx, seed=1)
    session = CalibrationSession(omx, DynamixelBus(url, latency_timer_ms=0.5))
    session.begin()
    session.capture_zero()
    for spec in omx.servos[:-1]:
        lo, hi = truth.span(spec.joint)
        _pose(sim_bus, truth, {spec.joint: lo})
        session.sample()
        _pose(sim_bus, truth, {spec.joint: hi})
        session.sample()
    with pytest.raises(CalibrationError, match=r"did not move through a range .*: gripper"):
        session.finish_range()
    assert session.step is Step.RANGE
    lo, hi = truth.span("gripper")
    _pose(sim_bus, truth, {"gripper": lo})
    session.finish_range()
    assert session.step is Step.DIRECTION
    with pytest.raises(CalibrationError, match="'direction'"):
        session.capture_zero()
    session.close()


def test_a_joint_not_nudged_keeps_its_direction(omx, simbus):
    sim_bus, url = simbus(omx)
    truth = truth_for(omx, seed=3)
    session = CalibrationSession(omx, DynamixelBus(url, latency_timer_ms=0.5))
    session.begin()
    session.capture_zero()
    for spec in omx.servos:
        for q in truth.span(spec.joint):
            _pose(sim_bus, truth, {spec.joint: q})
            session.sample()
    _pose(sim_bus, truth, {s.joint: 0.0 for s in omx.servos})
    session.finish_range()
    _pose(sim_bus, truth, {"joint2": 0.2})
    directions = session.capture_direction()
    assert session.unmoved == ["joint1", "joint3", "joint4", "gripper"]
    assert directions["joint2"] == truth.specs["joint2"].direction
    assert all(directions[j] == omx.servo(j).direction for j in session.unmoved)
    session.close()


def test_the_margin_must_be_a_finite_angle(omx, simbus):
    _, url = simbus(omx)
    for bad in (-0.1, math.nan, math.inf):
        with pytest.raises(CalibrationError, match="margin"):
            CalibrationSession(omx, DynamixelBus(url), bad)
