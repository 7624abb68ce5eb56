# OpenMANIPULATOR-X picks an object up and puts it down, going in and out in straight lines
# (a robot programmer's MoveL beside MoveJ). A key's `path: {line: end_effector}` makes the
# segment after it a straight line of the gripper's point, from this key's pose to the next
# key's; the key's interpolation is the time law along it (ease: at rest at both ends). The
# other segments move joint by joint. Keys at the ends of a line set every arm joint, so the
# arm is at rest where a line starts and ends. The gripper's direction (the config's effector
# axis) turns evenly along a line unless the path says `turn: pitch` (its tilt in the arm's
# plane only) or `turn: free` (the point only).
version: 2
arm: ../configs/openmanipulator_x.yaml
poses:
  home: {joint1: 0.0, joint2: -1.05, joint3: 0.35, joint4: 0.7, gripper: 0.0}
  above_pick_open: {joint1: 0.6, joint2: -0.2, joint3: 0.1, joint4: 1.0, gripper: 0.018}
  above_pick: {joint1: 0.6, joint2: -0.2, joint3: 0.1, joint4: 1.0}
  at_pick: {joint1: 0.6, joint2: 0.2, joint3: 0.2, joint4: 0.95}
  above_place: {joint1: -0.6, joint2: -0.2, joint3: 0.1, joint4: 1.0}
  at_place: {joint1: -0.6, joint2: 0.2, joint3: 0.2, joint4: 0.95}
  open: {gripper: 0.018}
  grip: {gripper: 0.004}
keyframes:
- time: 0.0
  pose: home
- time: 2.0
  pose: above_pick_open
  interpolation: ease
  path: {line: end_effector}    # straight down onto the object
- time: 3.5
  pose: at_pick
  interpolation: ease
- time: 4.1
  pose: grip                    # the arm stands still from 3.5 to 4.4 s
  interpolation: ease
- time: 4.4
  pose: at_pick
  interpolation: ease
  path: {line: end_effector}    # straight up with it
- time: 5.9
  pose: above_pick
  interpolation: ease
  path: {line: end_effector, turn: pitch}   # across at the same height; four joints cannot
                                # hold the gripper's direction off their plane, but they hold its
                                # tilt in it: pitch turns that evenly while the base swings round
- time: 7.4
  pose: above_place
  interpolation: ease
  path: {line: end_effector}    # and down
- time: 8.4
  pose: at_place
  interpolation: ease
- time: 8.9
  pose: open
  interpolation: ease
- time: 9.2
  pose: at_place
  interpolation: ease
  path: {line: end_effector}
- time: 10.4
  pose: above_place
- time: 11.9
  pose: home
  hold: 0.5
