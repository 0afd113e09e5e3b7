# Paper case 2 (Båberg et al., ICRA 2016): orbit upwards over the cube and back down at a fixed
# distance, a cylinder beside the base. Format: README.md in this folder.
duration: 24.0   # s
period: 0.004    # s
mode: orbit
robot:
  base: {x: 0.0, y: 0.0, theta: 0.0}           # m, m, rad: at the origin, facing +x
  arm: [2.967, 2.2, -1.5, 1.75, 2.923]         # rad, q1..q5: camera low (0.20 m), 13 deg off the cube
scene:
  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}   # m
  obstacles:
    - {cylinder: [0.2, -0.9], radius: 0.1}      # m
limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}   # m
operator:
  # up at 0.03 m/s for 2..12 s, still for 12..14 s, down at 0.03 m/s for 14..24 s, then released
  vz: {steps: {times: [2.0, 10.0, 12.0], values: [0.025, 0.0, -0.025]}, end: 20.0}   # s, m/s
  r_d: {constant: 0.45}   # m
