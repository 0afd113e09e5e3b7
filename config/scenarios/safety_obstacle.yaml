# Safety: orbit sideways (+y in {e}: the base moves towards +y world) with a cylinder standing on
# the base's circle around the cube; the obstacle bound must keep the base footprint r_r clear of
# it. Format: README.md in this folder.
duration: 20.0   # s
period: 0.004    # s
mode: orbit
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: at the origin, facing +x
  arm: [2.967, 1.833, -1.326, 1.876, 2.923]    # rad, q1..q5 (URDF convention)
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m
  obstacles:
    - {cylinder: [0.0, 0.7], radius: 0.1, height: 0.5}   # m; on the base's way round the cube
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}   # m
operator:
  vy: {constant: 0.1, start: 1.0, end: 19.0}   # m/s, s
  r_d: {constant: 0.55}                        # m
