# Safety: pan mode, the operator rolls the camera about its optical axis at 1 rad/s for 8 s
# (8 rad, more than joint 5's whole range); the joint-limit bound must stop joint 5 short of its
# limit. Format: README.md in this folder.
duration: 10.0   # s
period: 0.004    # s
mode: pan
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: at the origin, facing +x
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]    # rad, q1..q5 (URDF convention)
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}   # m
operator:
  wx: {constant: 1.0, start: 1.0, end: 9.0}   # rad/s, s
