# A full 360° orbit around the cube: sideways at 0.12 m/s for one circumference of radius 0.55 m
# (2π · 0.55 / 0.12 = 28.8 s, from 1.0 to 29.8 s), then 4.2 s to settle. Format: README.md.
duration: 34.0   # s
period: 0.004    # s
mode: orbit
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: at the origin, facing +x
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]    # rad, q1..q5 (URDF convention)
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}   # m
operator:
  vy: {constant: 0.12, start: 1.0, end: 29.8}   # m/s, s
  r_d: {constant: 0.55}                         # m
