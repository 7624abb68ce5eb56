# ROBOTIS OpenMANIPULATOR-X (RM-X52-TNM): four XM430-W350 in the arm, one in the gripper.
# Kinematics from the manufacturer's description, ROBOTIS-GIT/open_manipulator
#   open_manipulator_description/urdf/open_manipulator_x/open_manipulator_x_arm.urdf.xacro
#   at 3fd6fa94727f863deec52d4f461f39a5fe4d2b10; there, as here, the second finger
#   (gripper_sub) mimics the first. Angles in rad, lengths in m.
version: 1
name: OpenMANIPULATOR-X
joints:
  - {name: joint1, type: revolute, axis: [0, 0, 1], xyz: [0.012, 0, 0], limits: [-3.14159, 3.14159]}
  - {name: joint2, parent: joint1, type: revolute, axis: [0, 1, 0], xyz: [0, 0, 0.0595], limits: [-1.5, 1.5]}
  - {name: joint3, parent: joint2, type: revolute, axis: [0, 1, 0], xyz: [0.024, 0, 0.128], limits: [-1.5, 1.4]}
  - {name: joint4, parent: joint3, type: revolute, axis: [0, 1, 0], xyz: [0.124, 0, 0], limits: [-1.7, 1.97]}
  - {name: gripper, parent: joint4, type: prismatic, axis: [0, 1, 0], xyz: [0.0817, 0.021, 0], limits: [-0.010, 0.019]}
  - {name: gripper_sub, parent: joint4, type: prismatic, axis: [0, -1, 0], xyz: [0.0817, -0.021, 0], limits: [-0.010, 0.019], mimic: {joint: gripper}}
effectors:
  - {name: end_effector, joint: joint4, point: [0.126, 0, 0], axis: [1, 0, 0]}   # axis: the gripper's approach
  - {name: gripper, joint: gripper, point: [0, 0, 0]}
  - {name: gripper_sub, joint: gripper_sub, point: [0, 0, 0]}
servos:
  joint1: {id: 11, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  joint2: {id: 12, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  joint3: {id: 13, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  joint4: {id: 14, model: XM430-W350, max_velocity: 2.5, max_acceleration: 10.0}
  # The gripper's fingers travel about 1 cm per 1 rad of the servo horn.
  gripper: {id: 15, model: XM430-W350, ratio: 100.0, max_velocity: 0.02, max_acceleration: 0.2}
bus:
  port: null          # null: the simulated bus; a real arm: /dev/ttyUSB0 (U2D2)
  baudrate: 1000000
  protocol: 2
poses:
  home: {joint1: 0.0, joint2: -1.05, joint3: 0.35, joint4: 0.70, gripper: 0.0}
  rest: {joint1: 0.0, joint2: -1.2, joint3: 1.3, joint4: 0.0, gripper: 0.0}
collision:
  # Capsules around each link's joint-to-joint segment. Link widths from the ROBOTIS parts:
  # the XM430-W350 body is 28.5 x 46.5 x 34 mm (e-Manual) and the frames around it are about
  # as wide, so a radius of 15 mm covers the 28.5 mm face of a servo.
  radius: 0.015
  floor: 0.0          # the base plate stands on the table top, at joint1's height
  shapes:
    # joint1's servo body sits below the turntable and belongs to the base; the turning
    # bracket starts 20 mm up and reaches joint2.
    joint1:
      - {type: capsule, from: [0, 0, 0.02], to: [0, 0, 0.0595], radius: 0.015}
    # The wrist: the gripper servo and palm (about 40 mm across) out to the fingers' root.
    joint4:
      - {type: capsule, from: [0, 0, 0], to: [0.07, 0, 0], radius: 0.02}
    # Each finger: 44 mm long out to the end effector, 15 mm thick.
    gripper:
      - {type: capsule, from: [0, 0, 0], to: [0.044, 0, 0], radius: 0.0075}
    gripper_sub:
      - {type: capsule, from: [0, 0, 0], to: [0.044, 0, 0], radius: 0.0075}
    # The base: joint1's servo standing on the base plate, 46.5 mm tall.
    base:
      - {type: capsule, from: [0.012, 0, 0.017], to: [0.012, 0, 0.025], radius: 0.017}
  allowed:
    # Added by robopose collisions --suggest from 10000 random poses (seed 0).
    - {pair: [base, joint2], reason: "never in contact in 10000 random poses (closest 2.3 mm)"}
    - {pair: [joint3, gripper], reason: "never in contact in 10000 random poses (closest 54.0 mm)"}
    - {pair: [joint1, floor], reason: "5.0 mm apart in every one of 10000 random poses: no joint moves them"}
    - {pair: [joint3, gripper_sub], reason: "never in contact in 10000 random poses (closest 54.1 mm)"}
    - {pair: [gripper, gripper_sub], reason: "never in contact in 10000 random poses (closest 7.2 mm)"}
