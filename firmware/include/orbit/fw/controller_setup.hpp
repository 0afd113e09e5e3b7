// The one place where orbitd.yaml's values become the controller's parameters. Init-time only.
#pragma once

#include "orbit/control/controller_params.hpp"
#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config.hpp"

namespace orbit::fw {

control::ControllerParams controller_params_from(const OrbitdConfig& cfg,
                                                 const control::RobotModel& model);

}  // namespace orbit::fw
