// Builds the robot model and the simulator's parameters from a validated OrbitdConfig: the one
// place where config keys meet the simulator's and the controller's structs. Init-time only.
#pragma once

#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/sim/sim_config.hpp"

namespace orbit::fw {

// load_robot_model(cfg.robot.urdf) plus the mecanum parameters from the config (the URDF loader
// leaves them zero on purpose). Throws ConfigError.
control::RobotModel robot_model_from_config(const OrbitdConfig& cfg);

// The simulator parameters the config defines (lags, acceleration limits, noise, seed,
// quantization, sensor ranges); everything else keeps sim::SimConfig's facts-sheet defaults.
sim::SimConfig sim_config_from(const OrbitdConfig& cfg);

}  // namespace orbit::fw
