# Interbotix PincherX-100 (px100): five XL430-W250 (waist, shoulder, elbow, wrist angle, gripper).
# Kinematics in px100.urdf, from Interbotix/interbotix_ros_manipulators
#   interbotix_ros_xsarms/interbotix_xsarm_descriptions/urdf/px100.urdf.xacro
#   at 0bb2b0e6d0e619bff02cf74dbd5af5681dcf80c9 (the fingers are a mimic pair there too).
# Servo IDs 1-5, 1 Mbps (Baud_Rate 3), protocol 2, and the sleep pose: the same repository's
#   interbotix_ros_xsarms/interbotix_xsarm_control/config/px100.yaml. Interbotix reverses the
#   shoulder, elbow and wrist servos with Drive_Mode 1; here direction -1 does it, with the
#   servos' Drive Mode left normal (robopose calibrate --adopt records a servo's own setting).
# The gripper servo turns the finger linkage; the fingers (left_finger, and right_finger
# mimicking it) have no servo of their own. Angles in rad, lengths in m.
version: 1
name: PincherX-100
urdf: px100.urdf
effectors:   # amends the imported ee_gripper_link: the gripper's approach (x, as Interbotix draws it)
  - {name: ee_gripper_link, axis: [1, 0, 0]}
servos:
  waist: {id: 1, model: XL430-W250, max_velocity: 2.0, max_acceleration: 8.0}
  shoulder: {id: 2, model: XL430-W250, direction: -1, max_velocity: 2.0, max_acceleration: 8.0}
  elbow: {id: 3, model: XL430-W250, direction: -1, max_velocity: 2.0, max_acceleration: 8.0}
  wrist_angle: {id: 4, model: XL430-W250, direction: -1, max_velocity: 2.5, max_acceleration: 10.0}
  gripper: {id: 5, model: XL430-W250, limits: [-1.5, 1.5], max_velocity: 3.0, max_acceleration: 12.0}
bus:
  port: null          # null: the simulated bus; a real arm: /dev/ttyDXL (U2D2)
  baudrate: 1000000
  protocol: 2
poses:
  home: {waist: 0.0, shoulder: 0.0, elbow: 0.0, wrist_angle: 0.0, gripper: 0.0, left_finger: 0.015}
  sleep: {waist: 0.0, shoulder: -1.88, elbow: 1.5, wrist_angle: 0.8, gripper: 0.0, left_finger: 0.015}
  reach: {waist: 0.5, shoulder: 0.6, elbow: -0.4, wrist_angle: 0.3, gripper: 0.0, left_finger: 0.037}
collision:
  radius: 0.015       # the XL430-W250 is 28.5 x 46.5 x 34 mm
  floor: 0.0          # the base plate stands on the table top
  allowed:
    # Added by robopose collisions --suggest from 3000 random poses (seed 0).
    - {pair: [base, shoulder], reason: "never in contact in 3000 random poses (closest 4.1 mm)"}
    - {pair: [elbow, gripper], reason: "never in contact in 3000 random poses (closest 27.5 mm)"}
    - {pair: [elbow, left_finger], reason: "never in contact in 3000 random poses (closest 45.1 mm)"}
    - {pair: [elbow, right_finger], reason: "never in contact in 3000 random poses (closest 44.4 mm)"}
    - {pair: [gripper, left_finger], reason: "in contact in the home pose"}
    - {pair: [gripper, right_finger], reason: "in contact in the home pose"}
    - {pair: [left_finger, right_finger], reason: "in contact in the home pose"}
    - {pair: [waist, floor], reason: "35.9 mm apart in every one of 3000 random poses: no joint moves them"}
