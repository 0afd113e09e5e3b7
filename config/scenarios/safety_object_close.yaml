# Safety: the operator dollies in below the camera-object minimum (the config's
# sensor_object_min_distance, 0.15 m): r_min is lowered to 0.1 m so the distance limit does not
# stop it first, and the object-distance bound must. Format: README.md in this folder.
duration: 12.0   # s
period: 0.004    # s
mode: orbit
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: at the origin, facing +x
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]    # rad, q1..q5 (URDF convention)
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.1, r_max: 0.9}   # m
operator:
  r_d: {steps: {times: [0.0, 3.0, 6.0], values: [0.55, 0.3, 0.1]}}   # s, m
