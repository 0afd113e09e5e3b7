# A scenario with one fault: the period is negative (orbitd must refuse it with file:line).
duration: 5.0
period: -0.004
mode: orbit
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}
operator:
  vy: {constant: 0.05}
