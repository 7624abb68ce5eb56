# The OpenMANIPULATOR-X again, with its kinematics imported from URDF; servos as in
# openmanipulator_x.yaml. Leaf links (end_effector, gripper) become effectors.
version: 1
name: OpenMANIPULATOR-X (URDF)
urdf: openmanipulator_x.urdf
effectors:   # amends the imported end_effector: the gripper's approach, as in openmanipulator_x.yaml
  - {name: end_effector, axis: [1, 0, 0]}
servos:
  joint1: {id: 11, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  joint2: {id: 12, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  joint3: {id: 13, model: XM430-W350, max_velocity: 2.0, max_acceleration: 8.0}
  joint4: {id: 14, model: XM430-W350, max_velocity: 2.5, max_acceleration: 10.0}
  gripper: {id: 15, model: XM430-W350, ratio: 100.0, max_velocity: 0.02, max_acceleration: 0.2}
bus: {port: null, baudrate: 1000000, protocol: 2}
poses:
  home: {joint1: 0.0, joint2: -1.05, joint3: 0.35, joint4: 0.70, gripper: 0.0}
  rest: {joint1: 0.0, joint2: -1.2, joint3: 1.3, joint4: 0.0, gripper: 0.0}
# The collision shapes come from the URDF's <collision> cylinders (read as capsules), the
# same capsules as openmanipulator_x.yaml's; a shapes: entry here would replace a link's.
collision:
  radius: 0.015       # for any link the URDF gives no collision element
  floor: 0.0          # the base plate stands on the table top, at joint1's height
  allowed:            # as in openmanipulator_x.yaml
    # Added by robopose collisions --suggest from 10000 random poses (seed 0).
    - {pair: [base, joint2], reason: "never in contact in 10000 random poses (closest 2.3 mm)"}
    - {pair: [joint3, gripper], reason: "never in contact in 10000 random poses (closest 54.0 mm)"}
    - {pair: [joint1, floor], reason: "5.0 mm apart in every one of 10000 random poses: no joint moves them"}
    - {pair: [joint3, gripper_sub], reason: "never in contact in 10000 random poses (closest 54.1 mm)"}
    - {pair: [gripper, gripper_sub], reason: "never in contact in 10000 random poses (closest 7.2 mm)"}
