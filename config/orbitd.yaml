# orbitd configuration. Loaded and validated once at start-up (firmware/src/config.cpp); any
# missing, unknown, mistyped, non-finite, out-of-range or inconsistent value stops orbitd with
# "file:line: key.path: what is wrong". SI units throughout.
#
# Every key is REQUIRED unless its comment says "optional, default X". Ranges in [] / () are the
# validator's admissible intervals (sanity bounds, not tuning advice).

robot:
  # Robot description, relative to this file's directory (or absolute). Must exist.
  urdf: youbot.urdf
  # Mecanum base, youbot_driver FourSwedishWheelOmniBaseKinematic (facts §2). These override the
  # URDF: the kinematics the drives were calibrated with are youbot_driver's.
  mecanum:
    wheel_radius: 0.0475  # m, (0, 0.5]; MD base.urdf.xacro L26
    lx: 0.235             # m, (0, 2]; half of the 0.47 m front-rear wheel distance
    ly: 0.15              # m, (0, 2]; half of the 0.30 m left-right wheel distance
  # Base twist limits in the base frame (LUH module_base_controller/params.yaml).
  base_max_velocity:
    vx: 0.8   # m/s, (0, 2]
    vy: 0.8   # m/s, (0, 2]
    wz: 1.6   # rad/s, (0, 4]
  # Base acceleration limits. Derived from the wheel drives' AP11 = 8.106 rad/s² (facts §2):
  # linear 8.106 * 0.0475 = 0.385 m/s², angular 0.385 / (lx + ly) = 1.0 rad/s²; kept ~10 % below
  # so the drive's own ramp never distorts the commanded profile.
  base_max_acceleration:
    vx: 0.35  # m/s², (0, 5]
    vy: 0.35  # m/s², (0, 5]
    wz: 0.9   # rad/s², (0, 10]
  # Arm joint acceleration limits, joints 1..5: the drives' AP11 (facts §1, YA arm-N.cfg). 5 values.
  arm_max_acceleration: [1.343, 1.343, 2.094, 2.950, 2.950]  # rad/s², each (0, 20]
  # Fraction of the URDF joint velocity limits (pi/2 rad/s) the controller may use, (0, 1].
  arm_velocity_scale: 0.5
  # Wheel drive limits at the wheel (facts §2, YA base*.cfg): AP4 = 16.21 rad/s; AP11 = 8.106 rad/s²,
  # kept 10 % below. The controller bounds the wheels' acceleration as well as each twist axis':
  # combined translation and rotation can ask more of a wheel than either alone.
  wheel_max_velocity: 16.21     # rad/s, (0, 100]; optional, default 16.21
  wheel_max_acceleration: 7.3   # rad/s², (0, 100]; optional, default 7.3

loop:
  period: 0.004            # s, (0, 0.1]; optional, default 0.004 (250 Hz, DESIGN §1)
  rt_priority: 80          # SCHED_FIFO priority of the RT thread, [1, 99]
  cpu: 1                   # CPU the RT thread is pinned to, [0, 1023]
  overrun_fault_count: 5   # K consecutive loop overruns -> FAULT, [1, 1000]

control:
  k_e: 2.0    # 1/s, (0, 100]; feedback gain of the task (equality) rows: error time constant 1/k_e
  k_ie: 2.0   # 1/s, (0, 100]; gain of the safety (inequality) rows f' <= -k_ie (f - b)
  # Diagonal of Q in the objective u^T Q u, order (qd1..qd5, vx, vy, wz); 8 values, each (0, 1e6].
  # The base costs more than the arm so small motions stay in the arm (paper §IV).
  q_diagonal: [1.0, 1.0, 1.0, 1.0, 1.0, 4.0, 4.0, 2.0]
  # Redundancy: the arm's part of u^T Q u is taken around qd = -posture_gain (q - q_mid), so the
  # motion the tasks leave free drifts towards mid-range instead of into a joint limit.
  posture_gain: 0.5        # 1/s, [0, 100]; optional, default 0.5; 0 = plain min |u|_Q
  qp_max_iterations: 100   # QP iteration cap, [1, 10000]; hitting it is a counted fallback (DESIGN §5)
  # Weights of the soft task rows, relative to Q (dimensionless), each (0, 1e6]. Large against Q so
  # the tasks are met to within ~Q/weight (measured: the paper cases track the operator to 5-7 % RMS);
  # the safety rows are hard constraints, not weights.
  task_weights:
    distance: 10000.0        # orbit: ||p_o_e|| = r_d
    centering: 10000.0       # orbit: object on the optical axis
    roll: 10000.0            # orbit: no roll about the line of sight
    operator_motion: 10000.0 # orbit: operator's y/z velocity of {e}
    pan: 10000.0             # pan: operator's 6-D twist of {e}

safety:
  z_min: 0.05                       # m, [-1, 2]; lowest height of the wrist camera above the floor
  r_r: 0.15                         # m, (0, 5]; clearance between the base footprint rectangle
                                    #   (0.58 x 0.38 m, from the URDF) and any obstacle
  r_min: 0.25                       # m, (0, 5]; smallest orbit distance r_d; must be < r_max
  r_max: 1.0                        # m, (0, 5]; largest orbit distance; <= wrist depth range_max
  sensor_object_min_distance: 0.15  # m, (0, 5]; camera to object surface; <= r_min, > depth range_min
  bound_margin: 0.005               # m, [0, 0.5]; optional, default 0.005; the controller keeps
                                    #   distance bounds this far inside: the drives lag ~20-50 ms
  obstacle_range: 1.5               # m, (0, 20]; optional, default 1.5; farther obstacles get no row
  joint_limit_margin: 0.05          # rad, [0, 0.5]; kept clear of each URDF joint limit
  damper_gain: 1.0                  # 1/s, (0, 100]; joint-limit velocity damper gain

timeouts:
  operator_command: 0.25   # s, (0, 10]; older input -> decelerate to 0 (> loop.period)
  range_sensor_stale: 0.3  # s, (0, 10]; 3 scanner periods (10 Hz) without a reading -> decelerate
  object_lost: 1.0         # s, (0, 60]; no object on the optical axis this long -> leave orbit
  drive_missed_cycles: 5   # N consecutive cycles without drive feedback -> FAULT, [1, 1000]

sensors:
  # Wrist RGB-D depth along the optical axis (chosen: a short-range RGB-D camera).
  wrist_depth:
    range_min: 0.1   # m, [0, 20]; must be < range_max
    range_max: 2.0   # m, (0, 20]
  # Base laser scanner, Hokuyo URG-04LX specification.
  scanner:
    range_min: 0.02  # m, [0, 60]; must be < range_max
    range_max: 5.6   # m, (0, 60]

# The object estimate from the wrist depth sensor (optional section; these are the defaults).
# Per frame: the rays within roi_half_angle of the optical axis, inliers within a robust band of
# their median range, the plane through them cut with the axis. Over time: estimates within
# jump_threshold of the pivot are low-pass filtered, farther ones move it after jump_frames
# agreeing frames; timeouts.object_lost without a confident frame -> orbit stops.
object:
  depth_offset: 0.0         # m, [0, 1]; pivot this far behind the seen surface, along the view
  roi_half_angle: 0.14      # rad, [0.01, 0.5]; region of interest around the optical axis (8 deg)
  min_inlier_fraction: 0.4  # [0.05, 1]; of the ROI's rays (holes count against it)
  max_spread: 0.015         # m, [0.001, 0.2]; RMS residual of the inliers' plane
  jump_threshold: 0.03      # m, [0.005, 1]
  jump_frames: 3            # [1, 100]
  filter_gain: 0.3          # [0.01, 1]; 1 = no filtering

# The base scanner's obstacles (optional section; these are the defaults). Each scan's points are
# clustered; each cluster is offered as a circle covering it (never nearer than it is); clusters
# are remembered in the world while the base turns away (the scanner sees 240 deg at the front),
# cleared when a later ray sees through them, and forgotten after memory_time unseen.
scan_memory:
  max_points: 32       # [1, 32]; obstacles offered to the QP, nearest to the footprint first
  cluster_radius: 0.05 # m, [0.005, 0.5]; neighbouring points closer than this are one cluster
  max_radius: 0.02     # m, [0, 0.5]; a cluster is split beyond a circle of this radius
  memory_time: 10.0    # s, [0.1, 600]; kept this long after it was last seen
  clear_margin: 0.05   # m, [0, 1]; a ray must reach this far beyond an obstacle to clear it
  max_distance: 2.0    # m, [0.1, 20]; from the footprint: farther obstacles are not kept

sim:
  joint_lag: 0.020             # s, [0, 1]; optional, default 0.020; joint velocity loop time constant
  base_lag: 0.05               # s, [0, 1]; wheel velocity loop time constant
  joint_position_noise_std: 0.0  # rad, [0, 0.1]; optional, default 0.0; on joint feedback
  range_noise_std: 0.0         # m, [0, 0.5]; optional, default 0.0; per range ray
  odometry_position_noise_std: 0.0  # m, [0, 0.5]; optional, default 0.0; on odometry x and y
  odometry_heading_noise_std: 0.0   # rad, [0, 0.5]; optional, default 0.0; on odometry theta
  seed: 1                      # noise seed, [0, 9e15]; optional, default 1
  quantization: false          # round encoder readings to the drive resolution; optional, default false

# The operator's commands (orbitd --input udp:PORT or joystick:DEVICE) arrive normalized to
# [-1, 1] per axis; these are the speeds at full deflection (turbo multiplies them). The safety
# rows and the velocity and acceleration limits still cap what results. Optional section.
operator:
  orbit_speed: 0.1        # m/s, (0, 1]; the camera around the object (sideways, up/down)
  dolly_speed: 0.1        # m/s, (0, 1]; how fast r_d changes
  pan_linear_speed: 0.1   # m/s, (0, 1]; the camera along its own axes
  pan_angular_speed: 0.3  # rad/s, (0, 3]; the camera about its own axes
  turbo_factor: 2.0       # [1, 5]; while the turbo button is held
  status_rate: 20         # Hz, [1, 100]; status packets back to the operator station

# SocketCAN HAL (orbitd --hal can): TMCL over CAN to the youBot drives (hal/ and README "CAN").
# Module ids and reply ids are fixed (hal/include/orbit/hal/can/youbot_bus_layout.hpp): wheels
# LF, RF, LB, RB = 1..4, arm joints 1..5 = 5..9, gripper = 10; replies on id + 256. The whole
# section is optional; these are the defaults.
can:
  arm_interface: can0    # the arm's bus (joints, gripper); bring it up with orbit-can@can0
  base_interface: can1   # the base's bus (wheels); the same name as arm_interface = one shared bus
  bitrate: 1000000       # bit/s, [10000, 1000000]; as the interfaces are configured
  max_bus_load: 0.7      # (0, 1]; orbitd refuses a period whose worst-case TMCL traffic loads a
                         #   bus more (README "CAN bus budget": 68.8 % for the arm bus at 250 Hz)
  reply_timeout: 0.0015  # s, (0, 0.1], < loop.period; deadline of one device's feedback read.
                         #   The arm's 12 frames take 1.5 ms of 1 Mbit/s bus time worst case
  drive_timeout: 0.1     # s, [0.01, 10], > loop.period; drive watchdog (GP 90): without a
                         #   setpoint this long the drives stop by themselves (YA MotorControllerTimeout)
