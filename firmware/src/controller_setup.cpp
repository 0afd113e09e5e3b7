#include "orbit/fw/controller_setup.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "orbit/fw/config_error.hpp"

namespace orbit::fw {

control::ControllerParams controller_params_from(const OrbitdConfig& cfg,
                                                 const control::RobotModel& model) {
  control::ControllerParams p;
  p.period = cfg.loop.period;
  p.k_e = cfg.control.k_e;
  p.k_ie = cfg.control.k_ie;
  for (int i = 0; i < control::kDofs; ++i) {
    p.q_weight(i) = cfg.control.q_diagonal[static_cast<std::size_t>(i)];
  }
  const TaskWeights& w = cfg.control.task_weights;
  p.w_distance = w.distance;
  p.w_bearing = w.centering;
  p.w_roll = w.roll;
  p.w_velocity = w.operator_motion;
  p.w_pan = w.pan;
  p.max_iterations = cfg.control.qp_max_iterations;
  p.posture_gain = cfg.control.posture_gain;

  p.joint_margin = cfg.safety.joint_limit_margin;
  p.damper_gain = cfg.safety.damper_gain;
  for (int i = 0; i < control::kArmJoints; ++i) {
    const auto& j = model.arm.joints[static_cast<std::size_t>(i)];
    p.arm_velocity_limit(i) = cfg.robot.arm_velocity_scale * j.max_velocity;
    p.arm_acceleration_limit(i) = cfg.robot.arm_max_acceleration[static_cast<std::size_t>(i)];
  }
  p.base_velocity_limit =
      control::BaseTwist(cfg.robot.base_max_velocity.vx, cfg.robot.base_max_velocity.vy,
                         cfg.robot.base_max_velocity.wz);
  p.base_acceleration_limit =
      control::BaseTwist(cfg.robot.base_max_acceleration.vx, cfg.robot.base_max_acceleration.vy,
                         cfg.robot.base_max_acceleration.wz);

  p.wheel_speed_limit = cfg.robot.wheel_max_velocity;
  p.wheel_acceleration_limit = cfg.robot.wheel_max_acceleration;
  p.obstacle_range = cfg.safety.obstacle_range;
  p.bound_margin = cfg.safety.bound_margin;
  p.z_min = cfg.safety.z_min;
  p.r_r = cfg.safety.r_r;
  p.r_min = cfg.safety.r_min;
  p.r_max = cfg.safety.r_max;
  p.min_object_distance = cfg.safety.sensor_object_min_distance;
  // Kept above the floor: the camera origin and the fingertips (0.046 m finger origin + 0.045 m
  // finger length ahead of the palm along arm_link_5's z).
  p.altitude_points[0] = model.arm.link5_to_camera.translation();
  p.altitude_points[1] = model.arm.link5_to_palm * Eigen::Vector3d(0.0, 0.0, 0.09);
  p.altitude_point_count = 2;
  return p;
}

SupervisorLimits supervisor_limits_from(const OrbitdConfig& cfg) {
  auto ns = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); };
  SupervisorLimits l;
  l.operator_timeout_ns = ns(cfg.timeouts.operator_command);
  l.range_stale_timeout_ns = ns(cfg.timeouts.range_sensor_stale);
  l.drive_missed_cycles = cfg.timeouts.drive_missed_cycles;
  l.overrun_fault_count = cfg.loop.overrun_fault_count;
  return l;
}

control::ObjectEstimatorConfig object_estimator_config_from(const OrbitdConfig& cfg) {
  control::ObjectEstimatorConfig e;
  e.min_range = cfg.sensors.wrist_depth.range_min;
  e.max_range = cfg.sensors.wrist_depth.range_max;
  e.lost_timeout_ns = static_cast<std::int64_t>(std::llround(cfg.timeouts.object_lost * 1e9));
  e.depth_offset = cfg.object.depth_offset;
  e.roi_half_angle = cfg.object.roi_half_angle;
  e.min_inlier_fraction = cfg.object.min_inlier_fraction;
  e.max_spread = cfg.object.max_spread;
  e.jump_threshold = cfg.object.jump_threshold;
  e.jump_frames = cfg.object.jump_frames;
  e.filter_gain = cfg.object.filter_gain;
  if (const std::string_view why = e.validate(); !why.empty()) {
    throw ConfigError(cfg.source + ": object: " + std::string(why));
  }
  return e;
}

ObstacleMemoryConfig scan_memory_config_from(const OrbitdConfig& cfg) {
  ObstacleMemoryConfig m;
  m.max_points = cfg.scan_memory.max_points;
  m.cluster_radius = cfg.scan_memory.cluster_radius;
  m.max_radius = cfg.scan_memory.max_radius;
  m.memory_time = cfg.scan_memory.memory_time;
  m.clear_margin = cfg.scan_memory.clear_margin;
  m.max_distance = cfg.scan_memory.max_distance;
  if (const std::string_view why = m.validate(); !why.empty()) {
    throw ConfigError(cfg.source + ": scan_memory: " + std::string(why));
  }
  return m;
}

}  // namespace orbit::fw
