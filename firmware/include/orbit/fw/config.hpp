// orbitd's configuration (config/orbitd.yaml) as plain data, and its validating loader.
// Init-only: load_config allocates and throws orbit::fw::ConfigError; nothing here is used on the
// real-time path except the plain values copied out of OrbitdConfig (DESIGN §3).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "orbit/control/robot_model.hpp"
#include "orbit/control/types.hpp"
#include "orbit/fw/config_error.hpp"

namespace orbit::fw {

// Per-axis limits of the base twist (vx, vy in m/s or m/s², wz in rad/s or rad/s²).
struct BaseLimits {
  double vx = 0.0;
  double vy = 0.0;
  double wz = 0.0;
};

struct RobotConfig {
  std::string urdf;  // resolved path of the robot description (relative paths: config file's dir)
  control::MecanumModel mecanum;  // youbot_driver FourSwedishWheelOmniBaseKinematic parameters
  BaseLimits base_max_velocity;
  BaseLimits base_max_acceleration;
  std::array<double, control::kArmJoints> arm_max_acceleration{};  // rad/s², per joint
  double arm_velocity_scale = 0.0;  // (0, 1]: fraction of the URDF velocity limits actually used
  double wheel_max_velocity = 0.0;  // rad/s at the wheel
  double wheel_max_acceleration = 0.0;  // rad/s² at the wheel
};

struct LoopConfig {
  double period = 0.0;          // s
  int rt_priority = 0;          // SCHED_FIFO priority, 1..99
  int cpu = 0;                  // CPU the RT thread is pinned to
  int overrun_fault_count = 0;  // K consecutive overruns -> FAULT
};

// Weights of the soft task rows in the QP objective (dimensionless, relative to each other).
struct TaskWeights {
  double distance = 0.0;         // orbit: ||p_o_e|| = r_d
  double centering = 0.0;        // orbit: object on the optical axis (y, z of the unit bearing)
  double roll = 0.0;             // orbit: no roll about the line of sight
  double operator_motion = 0.0;  // orbit: operator's y/z velocity in {e}
  double pan = 0.0;              // pan: operator's 6-D twist of {e}
};

struct ControlConfig {
  double k_e = 0.0;   // 1/s, feedback gain of the equality (task) rows
  double k_ie = 0.0;  // 1/s, feedback gain of the inequality (safety) rows
  std::array<double, control::kDofs> q_diagonal{};  // u^T Q u weights, (qd1..qd5, vx, vy, wz)
  int qp_max_iterations = 0;
  double posture_gain = 0.0;  // 1/s, pull of the redundant arm motion towards mid-range
  TaskWeights task_weights;
};

struct SafetyConfig {
  double z_min = 0.0;  // m, minimum height of the wrist camera / palm above the floor
  double r_r = 0.0;    // m, minimum distance base_link centre to any obstacle point
  double r_min = 0.0;  // m, smallest orbit distance r_d the operator may dolly to
  double r_max = 0.0;  // m, largest orbit distance r_d
  double sensor_object_min_distance = 0.0;  // m, camera to object surface, hard floor
  double bound_margin = 0.0;        // m, distance bounds are imposed this far inside (drive lag)
  double obstacle_range = 0.0;      // m, obstacles farther than this from the footprint get no row
  double joint_limit_margin = 0.0;  // rad, kept clear of every URDF joint limit
  double damper_gain = 0.0;         // 1/s, joint-limit velocity damper
};

struct TimeoutConfig {
  double operator_command = 0.0;    // s, older operator input -> decelerate to 0
  double range_sensor_stale = 0.0;  // s, no fresh range reading -> decelerate
  double object_lost = 0.0;         // s, no object on the optical axis -> leave orbit
  int drive_missed_cycles = 0;      // N consecutive cycles without drive feedback -> FAULT
};

struct RangeLimits {
  double range_min = 0.0;  // m
  double range_max = 0.0;  // m
};

struct SensorConfig {
  RangeLimits wrist_depth;  // RGB-D depth along the optical axis
  RangeLimits scanner;      // base laser scanner (URG-04LX)
};

struct SimConfigValues {
  double joint_lag = 0.0;  // s, first-order lag time constant of the joint velocity loop
  double base_lag = 0.0;   // s, same for the wheels
  double joint_position_noise_std = 0.0;     // rad
  double range_noise_std = 0.0;              // m
  double odometry_position_noise_std = 0.0;  // m, on x and y
  double odometry_heading_noise_std = 0.0;   // rad
  std::uint64_t seed = 0;
  bool quantization = false;  // round encoder readings to the drives' resolution
};

// The SocketCAN HAL (--hal can): buses and the TMCL schedule's timing. Module ids are fixed by
// hal/include/orbit/hal/can/youbot_bus_layout.hpp.
struct CanConfig {
  std::string arm_interface;   // the arm's bus (joints 5..9, gripper 10)
  std::string base_interface;  // the base's bus (wheels 1..4); = arm_interface: one shared bus
  int bitrate = 0;             // bit/s, as the interfaces are configured (orbit-can@.service)
  double max_bus_load = 0.0;   // fraction of each bus's time the schedule may take
  double reply_timeout = 0.0;  // s, deadline of one device's feedback read each cycle
  double drive_timeout = 0.0;  // s, drive communication watchdog (GP 90) set at start-up
};

// The operator's normalized commands (gamepad, operator link) in robot units: full deflection of
// an axis asks for these speeds; turbo multiplies them. The controller's safety limits still cap
// whatever results.
struct OperatorConfig {
  double orbit_speed = 0.0;        // m/s of the camera around the object
  double dolly_speed = 0.0;        // m/s change of r_d
  double pan_linear_speed = 0.0;   // m/s of the camera in its own frame
  double pan_angular_speed = 0.0;  // rad/s
  double turbo_factor = 0.0;       // >= 1
  double status_rate = 0.0;        // Hz, status packets to the operator station
};

// The wrist depth object estimator (control::ObjectEstimatorConfig; its range limits come from
// sensors.wrist_depth, its lost timeout from timeouts.object_lost).
struct ObjectConfig {
  double depth_offset = 0.0;         // m, pivot behind the seen surface along the line of sight
  double roi_half_angle = 0.0;       // rad, rays within this angle of the optical axis
  double min_inlier_fraction = 0.0;  // of the ROI's rays, for a confident frame
  double max_spread = 0.0;           // m, RMS of the inliers' plane fit, for a confident frame
  double jump_threshold = 0.0;       // m, farther estimates need jump_frames agreeing frames
  int jump_frames = 0;
  double filter_gain = 0.0;  // (0, 1], low-pass gain of estimates near the pivot
};

// The base scanner's obstacle memory (fw::ObstacleMemoryConfig).
struct ScanMemoryConfig {
  int max_points = 0;           // obstacles offered to the QP, nearest first
  double cluster_radius = 0.0;  // m, neighbouring points closer than this are one cluster
  double max_radius = 0.0;      // m, largest circle one cluster is offered as
  double memory_time = 0.0;     // s, kept this long after last seen (behind the base)
  double clear_margin = 0.0;    // m, a ray this far beyond a remembered obstacle clears it
  double max_distance = 0.0;    // m from the footprint: farther obstacles are not kept
};

struct OrbitdConfig {
  std::string source;  // the file this was loaded from
  RobotConfig robot;
  LoopConfig loop;
  ControlConfig control;
  SafetyConfig safety;
  TimeoutConfig timeouts;
  SensorConfig sensors;
  CanConfig can;
  OperatorConfig operator_input;
  ObjectConfig object;
  ScanMemoryConfig scan_memory;
  SimConfigValues sim;
};

// Reads and validates path. Throws ConfigError("file:line: key.path: what is wrong") on the first
// problem: unreadable file, YAML syntax, missing or unknown or duplicate key, wrong type, NaN/Inf,
// value out of range, inconsistent pair, missing URDF file.
OrbitdConfig load_config(const std::string& path);

}  // namespace orbit::fw
