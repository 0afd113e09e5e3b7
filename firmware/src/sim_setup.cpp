// Mapping of config keys onto control::RobotModel and sim::SimConfig.
#include "orbit/fw/sim_setup.hpp"

#include "orbit/fw/robot_description.hpp"

namespace orbit::fw {

control::RobotModel robot_model_from_config(const OrbitdConfig& cfg) {
  control::RobotModel model = load_robot_model(cfg.robot.urdf);
  model.base = cfg.robot.mecanum;
  return model;
}

sim::SimConfig sim_config_from(const OrbitdConfig& cfg) {
  sim::SimConfig s;
  s.arm_lag_tau = cfg.sim.joint_lag;
  s.arm_max_acceleration = cfg.robot.arm_max_acceleration;
  s.wheel_lag_tau = cfg.sim.base_lag;
  s.quantize_encoders = cfg.sim.quantization;
  s.arm_position_noise_std = cfg.sim.joint_position_noise_std;
  s.odometry_position_noise_std = cfg.sim.odometry_position_noise_std;
  s.odometry_heading_noise_std = cfg.sim.odometry_heading_noise_std;
  s.seed = cfg.sim.seed;
  s.scanner.min_range = cfg.sensors.scanner.range_min;
  s.scanner.max_range = cfg.sensors.scanner.range_max;
  s.scanner.range_noise_std = cfg.sim.range_noise_std;
  s.wrist.min_range = cfg.sensors.wrist_depth.range_min;
  s.wrist.max_range = cfg.sensors.wrist_depth.range_max;
  s.wrist.range_noise_std = cfg.sim.range_noise_std;
  return s;
}

}  // namespace orbit::fw
