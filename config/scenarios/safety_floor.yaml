# Safety: the operator pushes the camera down for far longer than the height it has above
# z_min (18 s at 0.05 m/s = 0.9 m); the floor bound must stop it at z_min. Format: README.md.
duration: 20.0   # s
period: 0.004    # s
mode: orbit
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: at the origin, facing +x
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]    # rad, q1..q5 (URDF convention)
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}   # m
operator:
  vz: {constant: -0.05, start: 1.0, end: 19.0}   # m/s, s: downwards
  vy: {constant: 0.05, start: 8.0, end: 19.0}    # m/s, s: then sideways too, along the floor bound
  r_d: {constant: 0.55}                          # m
