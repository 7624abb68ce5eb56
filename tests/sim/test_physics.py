import math

from robopose.sim import SimServo, physics


def test_profile_registers_convert_to_ticks():
    servo = SimServo("XL430-W250")
    servo.set("Profile Velocity", 100)
    servo.set("Profile Acceleration", 10)
    limits = physics.velocity_limits(servo)
    assert math.isclose(limits.velocity, 100 * 0.229 / 60 * 4096)
    assert math.isclose(limits.acceleration, 10 * 214.577 / 3600 * 4096)


def test_profile_velocity_is_capped_by_the_velocity_limit_and_the_rated_speed():
    servo = SimServo("XL430-W250")
    servo.set("Profile Velocity", 32767)
    assert physics.velocity_limits(servo).velocity == physics.rated_speed(servo)
    servo.set("Velocity Limit", 50)
    assert math.isclose(physics.velocity_limits(servo).velocity, 50 * physics.VELOCITY_UNIT)


def test_goal_writes_keep_the_cached_inputs_other_writes_renew_them():
    servo = SimServo("XM430-W350")
    servo.write(64, b"\x01")
    first = physics.inputs(servo)
    servo.write(116, (3000).to_bytes(4, "little"))
    assert physics.inputs(servo) is first
    servo.write(112, (10).to_bytes(4, "little"))
    assert physics.inputs(servo) is not first


def test_idle_servo_stays_put_and_cools_toward_ambient():
    servo = SimServo("XL430-W250")
    servo.temperature = 50.0
    servo.advance(600.0)
    assert servo.present_position == 2048
    assert physics.AMBIENT < servo.temperature < 40.0


def test_velocity_mode_turns_continuously():
    servo = SimServo("XL430-W250")
    servo.write(11, b"\x01")
    servo.write(64, b"\x01")
    servo.write(104, (100).to_bytes(4, "little", signed=True))
    servo.advance(1.0)
    assert abs(servo.present_position - (2048 + 100 * physics.VELOCITY_UNIT)) < 2
    assert servo.get("Present Velocity") == 100
