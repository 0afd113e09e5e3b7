# Paper case 1's operator (sideways sine, r_d steps) with the pivot the robot would have: the wrist
# depth estimator's surface point (config section object:) instead of the cube's known centre.
# The base starts facing the cube, so the camera sees its front face from the first frame; the
# orbit waits (IDLE, "object lost") until the first confident frame. Format: README.md here.
duration: 30.0   # s
period: 0.004    # s, 250 Hz
mode: orbit
pivot: estimated
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: the camera looks at the cube's front face
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]    # rad, q1..q5 (URDF convention)
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m; on the floor, 1 m ahead of the base
  obstacles:
    - {cylinder: [-0.1, 1.0], radius: 0.1}      # m; beside the base's path, no top: the row engages
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}   # m
operator:
  vy: {sine: {amplitude: 0.08, period: 20.0}, start: 2.0, end: 22.0}    # m/s, s: one full period
  r_d: {steps: {times: [0.0, 10.0, 20.0], values: [0.5, 0.6, 0.5]}}     # s, m
