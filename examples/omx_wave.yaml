# OpenMANIPULATOR-X waves: it rises from home, waves three times with the base and the wrist,
# and settles back home. The last pose is the first, so the loop is seamless.
version: 1
arm: ../configs/openmanipulator_x.yaml
loop: 2
poses:
  home: {joint1: 0.0, joint2: -1.05, joint3: 0.35, joint4: 0.7, gripper: 0.0}
  raised: {joint1: 0.0, joint2: -0.2, joint3: -0.9, joint4: 0.0, gripper: 0.015}
  wave_left: {joint1: 0.4, joint4: -0.35}
  wave_right: {joint1: -0.4, joint4: 0.35}
keyframes:
- time: 0.0
  pose: home
  interpolation: ease
  hold: 0.5
- time: 2.0
  pose: raised
  interpolation: smooth
- time: 2.8
  pose: wave_left
  interpolation: smooth
- time: 3.7
  pose: wave_right
  interpolation: smooth
- time: 4.6
  pose: wave_left
  interpolation: smooth
- time: 5.5
  pose: wave_right
  interpolation: smooth
- time: 6.4
  pose: wave_left
  interpolation: smooth
- time: 7.3
  pose: wave_right
  interpolation: smooth
- time: 8.1
  pose: raised
  interpolation: ease
  hold: 0.3
- time: 10.0
  pose: home
  interpolation: smooth
  hold: 0.5
