// Lockstep runs of a scenario: the simulator behind the HAL, the scenario's profiles as the
// operator, the real Cycle in between, one CSV row per cycle. As fast as the machine can.
#pragma once

#include <cstdint>
#include <string>

#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/operator_input.hpp"
#include "orbit/fw/scenario.hpp"

namespace orbit::fw {

// The scenario's operator profiles as an OperatorSource (always engaged).
class ScenarioOperator final : public OperatorSource {
 public:
  ScenarioOperator(const Scenario& scenario, std::int64_t t0_ns) noexcept
      : scenario_(scenario), t0_ns_(t0_ns) {}
  OperatorInput read(std::int64_t now_ns) noexcept override;

 private:
  const Scenario& scenario_;
  std::int64_t t0_ns_;
};

struct ScenarioSummary {
  std::int64_t cycles = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  std::int64_t non_optimal = 0;             // cycles whose QP status was not optimal
  double min_true_obstacle_distance = 0.0;  // m, footprint to the scene's obstacles and cube
  double min_camera_altitude = 0.0;         // m
};

// Throws ConfigError when the scenario does not fit the robot (q outside the limits, …).
ScenarioSummary run_scenario(const OrbitdConfig& cfg, const control::RobotModel& model,
                             const Scenario& scenario, const std::string& log_path);

}  // namespace orbit::fw
