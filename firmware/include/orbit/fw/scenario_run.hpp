// Lockstep runs of a scenario: the simulator behind the HAL, the scenario's profiles as the
// operator, the real Cycle in between, one CSV row per cycle. As fast as the machine can.
#pragma once

#include <cstdint>
#include <string>

#include <memory>

#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/cycle.hpp"
#include "orbit/fw/operator_input.hpp"
#include "orbit/fw/ray_fan_object_point.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/sim/sim_arm.hpp"
#include "orbit/sim/sim_base.hpp"
#include "orbit/sim/sim_range_sensors.hpp"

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

// Real drives instead of the simulated ones (--hal can): the rig's simulator then only carries the
// scene and the range sensors, and follows the drives' feedback (mirrored_drives.hpp).
// Real range sensors likewise (--scanner scip:…, --wrist depthd:…): each set one replaces the
// simulator's own.
struct ExternalDrives {
  hal::Arm* arm = nullptr;
  hal::Base* base = nullptr;
  hal::ObjectPointSensor* wrist = nullptr;
  hal::RangeSensor* scanner = nullptr;
};

// The scenario's scene for the simulator (and for the emulated robot's sensors, which must see
// the same). Throws ConfigError when it exceeds the simulator's capacity or is invalid.
sim::Scene scene_from(const Scenario& scenario);

enum class SimClock {
  lockstep,   // simulated time, as fast as the machine can (tests, the main job)
  real_time,  // the world stepped in real time on CLOCK_MONOTONIC (timing runs)
};

// A scenario's simulated robot and the real Cycle around it, built once (init: allocates and
// throws ConfigError); step() then runs one period in lockstep without allocating.
class LockstepRig {
 public:
  // operator_source: the operator instead of the scenario's profiles (a test injecting a stale
  // link or a released deadman wraps scenario_operator()); nullptr: the profiles.
  // drives: real arm and base (both set) instead of the simulated ones.
  LockstepRig(const OrbitdConfig& cfg, const control::RobotModel& model, const Scenario& scenario,
              OperatorSource* operator_source = nullptr, SimClock clock = SimClock::lockstep,
              ExternalDrives drives = {});
  LockstepRig(const LockstepRig&) = delete;
  LockstepRig& operator=(const LockstepRig&) = delete;

  std::int64_t cycles() const noexcept { return cycles_; }  // cycles the scenario lasts
  // Advances simulated time to the k-th release and runs the cycle there.
  void step(std::int64_t k) noexcept;
  // The true distance from the base footprint to the scene's obstacles and the cube.
  double true_obstacle_distance() const noexcept;
  const CycleRecord& record() const noexcept { return cycle_->record(); }
  double seconds(std::int64_t t_ns) const noexcept { return 1e-9 * double(t_ns - t0_ns_); }
  std::int64_t start_ns() const noexcept { return t0_ns_; }
  sim::Simulator& simulator() noexcept { return simulator_; }
  Cycle& cycle() noexcept { return *cycle_; }
  ScenarioOperator& scenario_operator() noexcept { return operator_; }
  sim::SimArm& arm() noexcept { return arm_; }
  sim::SimBase& base() noexcept { return base_; }
  sim::SimWristDepth& wrist() noexcept { return wrist_; }
  RayFanObjectPoint& wrist_object() noexcept { return wrist_object_; }
  sim::SimBaseScanner& scanner() noexcept { return scanner_; }
  hal::Clock& clock() noexcept { return *clock_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }
  // The footprint's distance to the scene's obstacles and cube for a given base pose. The scene
  // never changes after construction, so any thread may call this.
  double obstacle_distance_at(const control::BasePose& base) const noexcept;
  const control::ControllerParams& params() const noexcept { return params_; }

 private:
  const control::RobotModel& model_;
  control::ControllerParams params_;
  sim::Simulator simulator_;
  sim::SimArm arm_;
  sim::SimBase base_;
  sim::SimWristDepth wrist_;
  control::ObjectEstimatorConfig object_config_;
  RayFanObjectPoint wrist_object_;  // the simulated fan measured as orbit-depthd would
  sim::SimBaseScanner scanner_;
  std::unique_ptr<hal::Clock> clock_;
  std::unique_ptr<hal::Arm> mirrored_arm_;    // --hal can only
  std::unique_ptr<hal::Base> mirrored_base_;  // --hal can only
  // Real range sensors, their CLOCK_MONOTONIC stamps put on the cycle's clock (sensor_clock.hpp).
  std::unique_ptr<hal::ObjectPointSensor> external_wrist_;
  std::unique_ptr<hal::RangeSensor> external_scanner_;
  ScenarioOperator operator_;
  std::unique_ptr<Cycle> cycle_;  // built last, from everything above
  std::int64_t period_ns_ = 0;
  std::int64_t cycles_ = 0;
  std::int64_t t0_ns_ = 0;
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
