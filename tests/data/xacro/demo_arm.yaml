# A wrapper config: the kinematics from the xacro description, its arguments here, and the
# servos, bus and poses as in any config.
version: 1
name: Demo arm (xacro)
urdf: demo_arm_description/urdf/demo_arm.urdf.xacro
xacro_args: {robot_model: demo200, use_gripper: false}
servos:
  waist: {id: 1, model: XL430-W250}
  shoulder: {id: 2, model: XL430-W250}
  elbow: {id: 3, model: XL430-W250}
bus: {port: null, baudrate: 1000000, protocol: 2}
poses:
  home: {waist: 0.0, shoulder: -0.5, elbow: 1.0}
