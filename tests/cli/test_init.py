"""``robopose init``: a starting config from the servos on a simulated bus, which ``check``
accepts, on both protocols, with and without a URDF (joints matched by name and by order)."""

from __future__ import annotations

import math
import shutil

import pytest

import robopose.sim as sim
from robopose.cli.main import main
from robopose.config import load_arm
from robopose.drivers import ArmLink, DynamixelBus
from tests.drivers.calibration_arms import CONFIGS


def _init(url, out, *extra):
    return main(["init", "--port", url, "--out", str(out), *extra])


def test_a_protocol_2_bus_becomes_a_config_that_check_accepts(tmp_path, capsys):
    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    bus = sim.SimBus.from_arm(arm)
    bus[12].set("Min Position Limit", 1024)
    bus[12].set("Max Position Limit", 3072)
    bus[13].set("Velocity Limit", 200)
    out = tmp_path / "mine.yaml"
    with sim.registered("init-p2", bus) as url:
        assert _init(url, out) == 0
    text = out.read_text()
    assert "# placeholder" in text and "run robopose calibrate" in text
    assert main(["check", str(out)]) == 0, capsys.readouterr()
    made = load_arm(out)
    assert [(s.joint, s.id, s.model) for s in made.servos] == [
        (f"joint{k}", servo_id, "XM430-W350") for k, servo_id in enumerate((11, 12, 13, 14, 15), 1)]
    assert (made.bus.port, made.bus.baudrate, made.bus.protocol) == (url, 1_000_000, 2)
    j2 = made.tree.index("joint2")
    assert made.tree.lower[j2] == pytest.approx(-math.pi / 2, abs=1e-4)
    assert made.tree.upper[j2] == pytest.approx(math.pi / 2, abs=1e-4)
    assert made.servo("joint3").max_velocity == pytest.approx(200 * 0.229 * 2 * math.pi / 60, abs=1e-3)
    assert made.tree.joint("joint2").parent == "joint1"


def test_a_protocol_1_bus_becomes_a_config_that_check_accepts(tmp_path, capsys):
    arm = load_arm(CONFIGS / "phantomx_pincher.yaml")
    bus = sim.SimBus.from_arm(arm)
    bus[3].set("CW Angle Limit", 200)
    bus[3].set("CCW Angle Limit", 800)
    out = tmp_path / "pincher.yaml"
    with sim.registered("init-p1", bus) as url:
        assert _init(url, out, "--protocol", "1", "--ids", "0-10") == 0
    assert main(["check", str(out)]) == 0, capsys.readouterr()
    made = load_arm(out)
    assert [s.id for s in made.servos] == [1, 2, 3, 4, 5]
    assert {s.model for s in made.servos} == {"AX-12A"} and made.bus.protocol == 1
    step = math.radians(300) / 1023
    j3 = made.tree.index("joint3")
    assert made.tree.lower[j3] == pytest.approx((200 - 512) * step, abs=1e-4)
    assert made.tree.upper[j3] == pytest.approx((800 - 512) * step, abs=1e-4)


def test_with_a_urdf_servos_go_to_its_joints_by_name_then_in_order(tmp_path, capsys):
    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    shutil.copy(CONFIGS / "openmanipulator_x.urdf", tmp_path / "omx.urdf")
    out = tmp_path / "configs" / "omx_mine.yaml"
    out.parent.mkdir()
    with sim.registered("init-urdf", sim.SimBus.from_arm(arm)) as url:
        assert _init(url, out, "--urdf", str(tmp_path / "omx.urdf"), "--joint", "gripper=11",
                     "--joint", "joint1=15") == 0
    assert "urdf: ../omx.urdf" in out.read_text()
    assert main(["check", str(out)]) == 0, capsys.readouterr()
    made = load_arm(out)
    assert {s.joint: s.id for s in made.servos} == {"gripper": 11, "joint1": 15, "joint2": 12,
                                                    "joint3": 13, "joint4": 14}
    by_order = tmp_path / "by_order.yaml"
    order_bus = sim.SimBus.from_arm(arm)
    order_bus[14].set("Min Position Limit", 1500)
    with sim.registered("init-urdf-order", order_bus) as url:
        assert _init(url, by_order, "--urdf", str(tmp_path / "omx.urdf")) == 0
    made = load_arm(by_order)
    assert {s.joint: s.id for s in made.servos} == {"joint1": 11, "joint2": 12, "joint3": 13,
                                                    "joint4": 14, "gripper": 15}
    assert made.servo("joint1").limits is None  # the whole turn: nothing to narrow
    limits = made.servo("joint4").limits
    assert limits is not None and limits[0] == pytest.approx((1500 - 2048) * 2 * math.pi / 4096, abs=1e-4)


def test_servos_with_their_own_calibration_are_recorded_so_the_config_connects(tmp_path):
    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    bus = sim.SimBus.from_arm(arm)
    bus[11].set("Homing Offset", 512)
    bus[11].set("Operating Mode", 4)
    bus[12].set("Drive Mode", 1)
    out = tmp_path / "homed.yaml"
    with sim.registered("init-homed", bus) as url:
        assert _init(url, out) == 0
        made = load_arm(out)
        assert made.servo("joint1").registers.frame == (512, False)
        assert made.servo("joint1").registers.operating_mode == 4
        assert made.servo("joint2").registers.reverse
        ArmLink(made, DynamixelBus(url)).connect().close()


def test_an_existing_file_is_kept_unless_forced(tmp_path, capsys):
    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    out = tmp_path / "mine.yaml"
    out.write_text("# mine\n")
    with sim.registered("init-force", sim.SimBus.from_arm(arm)) as url:
        assert _init(url, out) == 2
        assert "already exists; pass --force" in capsys.readouterr().err
        assert out.read_text() == "# mine\n"
        assert _init(url, out, "--force") == 0
    assert load_arm(out).servos


def test_more_servos_than_urdf_joints_and_bad_names_are_refused(tmp_path, capsys):
    arm = load_arm(CONFIGS / "openmanipulator_x.yaml")
    bus = sim.SimBus.from_arm(arm)
    bus.add(sim.SimServo("XM430-W350", 20, baudrate=1_000_000))
    urdf = CONFIGS / "openmanipulator_x.urdf"
    with sim.registered("init-extra", bus) as url:
        assert _init(url, tmp_path / "a.yaml", "--urdf", str(urdf)) == 2
        assert "no joint left for servo(s) 20" in capsys.readouterr().err
        assert _init(url, tmp_path / "b.yaml", "--urdf", str(urdf), "--joint", "elbow=11") == 2
        assert "the URDF has no movable joint 'elbow'" in capsys.readouterr().err
        assert _init(url, tmp_path / "c.yaml", "--joint", "joint1=99") == 2
        assert "no servo 99 on the bus" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_nothing_on_the_bus_writes_nothing(tmp_path, capsys):
    with sim.registered("init-empty", sim.SimBus([])) as url:
        assert _init(url, tmp_path / "none.yaml") == 1
    assert "no servo answered" in capsys.readouterr().err
    assert not (tmp_path / "none.yaml").exists()
