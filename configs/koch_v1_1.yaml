# Koch v1.1 follower arm: XL430-W250 at the shoulder (pan, lift), XL330-M288 for the rest.
# Kinematics: the Koch follower's ROS description, AlexanderKoch-Koch/low_cost_robot
#   ros2_ws/src/low_cost_robot_description/urdf/low_cost_robot.xacro
#   at 3958a190794b6eafaaf6569f61a8ee9f141c3d47 (joint1..joint5, joint_gripper, renamed as
#   LeRobot names them); jess-moss/koch-v1-1 (1a553e1fa7d5404b51bbd83b99b0f7eba54888e0)
#   publishes the v1.1 parts as CAD only.
# Servos, IDs 1-6, protocol 2.0 at 1 Mbps: LeRobot's koch_follower
#   (huggingface/lerobot src/lerobot/robots/koch_follower/koch_follower.py at
#   7427f31801f944f5ec9ce53cda02862ce7d1638b).
# The description's joints are continuous; the limits below are a conservative range for the
# printed parts, to be narrowed by a calibration. Angles in rad, lengths in m.
version: 1
name: Koch v1.1 follower
joints:
  - {name: shoulder_pan, type: revolute, axis: [0, 0, 1], xyz: [0, 0, 0.039], limits: [-2.0, 2.0]}
  - {name: shoulder_lift, parent: shoulder_pan, type: revolute, axis: [-1, 0, 0], xyz: [-0.0002, 0, 0.0173], limits: [-1.6, 1.6]}
  - {name: elbow_flex, parent: shoulder_lift, type: revolute, axis: [1, 0, 0], xyz: [0.00025, 0.014791, 0.108347], limits: [-1.6, 1.6]}
  - {name: wrist_flex, parent: elbow_flex, type: revolute, axis: [1, 0, 0], xyz: [0.000125, 0.090467, 0.002747], limits: [-1.8, 1.8]}
  - {name: wrist_roll, parent: wrist_flex, type: revolute, axis: [0, 0, -1], xyz: [0.001353, 0.000007, -0.045], limits: [-2.8, 2.8]}
  - {name: gripper, parent: wrist_roll, type: revolute, axis: [0, -1, 0], xyz: [-0.0074, -0.00025, -0.01315], limits: [-0.2, 1.6]}
effectors:
  - {name: wrist, joint: wrist_roll, point: [0, 0, 0]}
  - {name: gripper, joint: gripper, point: [0, 0, 0]}
servos:
  shoulder_pan: {id: 1, model: XL430-W250, max_velocity: 2.0, max_acceleration: 8.0}
  shoulder_lift: {id: 2, model: XL430-W250, max_velocity: 2.0, max_acceleration: 8.0}
  elbow_flex: {id: 3, model: XL330-M288, max_velocity: 2.5, max_acceleration: 10.0}
  wrist_flex: {id: 4, model: XL330-M288, max_velocity: 2.5, max_acceleration: 10.0}
  wrist_roll: {id: 5, model: XL330-M288, max_velocity: 3.0, max_acceleration: 12.0}
  gripper: {id: 6, model: XL330-M288, max_velocity: 3.0, max_acceleration: 12.0}
bus:
  port: null          # null: the simulated bus; a real arm: /dev/ttyACM0 (OpenRB-150) or a U2D2
  baudrate: 1000000
  protocol: 2
poses:
  home: {shoulder_pan: 0.0, shoulder_lift: 0.0, elbow_flex: 0.0, wrist_flex: 0.0, wrist_roll: 0.0, gripper: 0.0}
  reach: {shoulder_pan: 0.0, shoulder_lift: 0.6, elbow_flex: -0.3, wrist_flex: 0.2, wrist_roll: 0.0, gripper: 0.8}
  left: {shoulder_pan: 0.8, shoulder_lift: 0.3, elbow_flex: -0.2, wrist_flex: 0.4, wrist_roll: 0.5, gripper: 0.0}
collision:
  radius: 0.015       # the XL330-M288 is 20 x 34 x 26 mm, the XL430-W250 28.5 x 46.5 x 34 mm
  floor: 0.0          # the base stands on the table top
  allowed:
    # Added by robopose collisions --suggest from 3000 random poses (seed 0).
    - {pair: [base, shoulder_lift], reason: "in contact in all 3000 random poses"}
    - {pair: [wrist_flex, gripper], reason: "in contact in all 3000 random poses"}
    - {pair: [shoulder_pan, floor], reason: "24.0 mm apart in every one of 3000 random poses: no joint moves them"}
