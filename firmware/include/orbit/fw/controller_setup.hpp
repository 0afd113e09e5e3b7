// The one place where orbitd.yaml's values become the controller's parameters. Init-time only.
#pragma once

#include "orbit/control/controller_params.hpp"
#include "orbit/control/object_estimator.hpp"
#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/obstacle_memory.hpp"
#include "orbit/fw/supervisor.hpp"

namespace orbit::fw {

control::ControllerParams controller_params_from(const OrbitdConfig& cfg,
                                                 const control::RobotModel& model);

// The fault table's timeouts and thresholds (config `timeouts`, `loop.overrun_fault_count`).
SupervisorLimits supervisor_limits_from(const OrbitdConfig& cfg);

// The wrist estimator's parameters; throws ConfigError if they do not pass validate() (the loader
// has range-checked each key, so this catches only combinations).
control::ObjectEstimatorConfig object_estimator_config_from(const OrbitdConfig& cfg);

// The scan memory's parameters; throws ConfigError if they do not pass validate().
ObstacleMemoryConfig scan_memory_config_from(const OrbitdConfig& cfg);

}  // namespace orbit::fw
