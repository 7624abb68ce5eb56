# The branching planar figure dances: it sways at the waist, stretches its telescopic spine,
# nods, and waves its arms in mirror image (the right arm's values are the left's negated).
version: 1
arm: ../configs/planar_branching.yaml
loop: forever
poses:
  home: {waist: 0.0, spine: 0.0, neck: 0.0, l_shoulder: 0.8, l_elbow: 0.4, l_wrist: 0.0,
    r_shoulder: -0.8, r_elbow: -0.4, r_wrist: 0.0}
  arms_up: {l_shoulder: -0.9, l_elbow: -0.5, l_wrist: -0.3, r_shoulder: 0.9, r_elbow: 0.5,
    r_wrist: 0.3}
  arms_wide: {l_shoulder: 0.0, l_elbow: 0.0, l_wrist: 0.0, r_shoulder: 0.0, r_elbow: 0.0,
    r_wrist: 0.0}
  sway_left: {waist: 0.25, neck: -0.3}
  sway_right: {waist: -0.25, neck: 0.3}
  tall: {spine: 0.08}
  short: {spine: 0.0}
keyframes:
- time: 0.0
  pose: home
  interpolation: smooth
  hold: 0.3
- time: 1.2
  pose: arms_wide
  interpolation: smooth
- time: 1.8
  pose: sway_left
  interpolation: smooth
- time: 2.6
  pose: arms_up
  interpolation: smooth
- time: 3.2
  pose: tall
  interpolation: smooth
- time: 3.6
  pose: sway_right
  interpolation: smooth
- time: 4.6
  pose: arms_wide
  interpolation: smooth
- time: 5.4
  pose: sway_left
  interpolation: smooth
- time: 6.2
  pose: short
  interpolation: smooth
- time: 6.6
  pose: arms_up
  interpolation: smooth
- time: 7.2
  pose: sway_right
  interpolation: smooth
- time: 8.4
  pose: home
  interpolation: smooth
  hold: 0.3
