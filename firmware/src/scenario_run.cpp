#include "orbit/fw/scenario_run.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "orbit/control/configuration_check.hpp"
#include "orbit/control/safety_rows.hpp"
#include "orbit/fw/controller_setup.hpp"
#include "orbit/fw/cycle.hpp"
#include "orbit/fw/mirrored_drives.hpp"
#include "orbit/fw/run_log.hpp"
#include "orbit/fw/sensor_clock.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/sim/lockstep_clock.hpp"
#include "orbit/sim/real_time_clock.hpp"
#include "orbit/sim/sim_arm.hpp"
#include "orbit/sim/sim_base.hpp"
#include "orbit/sim/sim_range_sensors.hpp"

namespace orbit::fw {

namespace {

double seconds_since(std::int64_t t0_ns, std::int64_t now_ns) noexcept {
  return 1e-9 * static_cast<double>(now_ns - t0_ns);
}

}  // namespace

namespace {

// The true smallest distance from the base footprint to the scene (cylinders, point poles and
// the cube's footprint): what the safety acceptance is judged on, independent of the sensors.
double true_obstacle_distance(const sim::Scene& scene, const control::RobotModel& model,
                              const control::BasePose& base) noexcept {
  const double hx = 0.5 * model.footprint.length;
  const double hy = 0.5 * model.footprint.width;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < scene.cylinder_count(); ++i) {
    const sim::Cylinder& c = scene.cylinder(i);
    d = std::min(d, control::base_circle_distance(base, hx, hy, {c.x, c.y}, c.radius).value);
  }
  for (int i = 0; i < scene.point_count(); ++i) {
    const sim::PointObstacle& p = scene.point(i);
    d = std::min(
        d, control::base_circle_distance(base, hx, hy, {p.x, p.y}, sim::kPointPoleRadius).value);
  }
  if (scene.has_cube()) {
    const sim::Cube& c = scene.cube();
    const control::ConvexPolygon square =
        control::square_polygon(c.center.head<2>(), 0.5 * c.edge, c.yaw);
    d = std::min(d, control::base_polygon_distance(base, hx, hy, square).value);
  }
  return d;
}

}  // namespace

OperatorInput ScenarioOperator::read(std::int64_t now_ns) noexcept {
  const double t = seconds_since(t0_ns_, now_ns);
  OperatorInput in;
  in.stamp_ns = now_ns;
  in.engaged = true;
  if (scenario_.mode == ScenarioMode::orbit) {
    in.mode = control::ControlMode::orbit;
    in.orbit.vy = scenario_.orbit_vy.at(t);
    in.orbit.vz = scenario_.orbit_vz.at(t);
    in.set_r_d = scenario_.orbit_r_d.active(t);
    in.r_d = scenario_.orbit_r_d.at(t);
  } else {
    in.mode = control::ControlMode::pan;
    for (int k = 0; k < 6; ++k) {
      in.pan(k) = scenario_.pan[static_cast<std::size_t>(k)].at(t);
    }
  }
  return in;
}

namespace {

// The scenario's own limits replace the config's safety values for the run.
control::ControllerParams scenario_params(const OrbitdConfig& cfg, const control::RobotModel& model,
                                          const Scenario& sc) {
  const auto q_check = control::check_arm_configuration(model.arm, sc.q);
  if (!q_check.ok()) {
    throw ConfigError(sc.source + ": robot.arm: joint " + std::to_string(q_check.joint + 1) + " " +
                      control::to_string(q_check.issue));
  }
  OrbitdConfig run_cfg = cfg;
  run_cfg.loop.period = sc.period;
  run_cfg.safety.z_min = sc.z_min;
  run_cfg.safety.r_r = sc.r_r;
  run_cfg.safety.r_min = sc.r_min;
  run_cfg.safety.r_max = sc.r_max;
  return controller_params_from(run_cfg, model);
}

// The scene is known, as V-REP's was for the paper: the obstacles and the object's footprint.
CycleOptions known_scene(const OrbitdConfig& cfg, const Scenario& sc, const sim::Scene& scene) {
  if (static_cast<int>(sc.cylinders.size() + sc.points.size()) > kMaxKnownObstacles) {
    throw ConfigError(sc.source + ": scene: more than " + std::to_string(kMaxKnownObstacles) +
                      " obstacles");
  }
  CycleOptions options;
  options.supervisor = supervisor_limits_from(cfg);
  options.pivot_w = sc.cube_center;
  options.pivot_known = true;
  options.pivot_from_estimator = sc.pivot == ScenarioPivot::estimated;
  options.object_estimator = object_estimator_config_from(cfg);
  options.scan_memory = scan_memory_config_from(cfg);
  for (int i = 0; i < scene.cylinder_count(); ++i) {
    const sim::Cylinder& c = scene.cylinder(i);
    options.known_obstacles[static_cast<std::size_t>(options.known_obstacle_count++)] = {
        Eigen::Vector2d(c.x, c.y), c.radius};
  }
  for (int i = 0; i < scene.point_count(); ++i) {
    const sim::PointObstacle& p = scene.point(i);
    options.known_obstacles[static_cast<std::size_t>(options.known_obstacle_count++)] = {
        Eigen::Vector2d(p.x, p.y), sim::kPointPoleRadius};
  }
  options.object_footprint =
      control::square_polygon(sc.cube_center.head<2>(), 0.5 * sc.cube_edge, sc.cube_yaw);
  return options;
}

std::unique_ptr<hal::Clock> make_clock(sim::Simulator& sim, SimClock kind) {
  if (kind == SimClock::real_time) {
    return std::make_unique<sim::RealTimeClock>(sim);
  }
  return std::make_unique<sim::LockstepClock>(sim);
}

sim::SimConfig scenario_sim_config(const OrbitdConfig& cfg, const Scenario& sc) {
  sim::SimConfig s = sim_config_from(cfg);
  s.initial_q = sc.q;
  s.initial_pose = sc.base;
  return s;
}

}  // namespace

sim::Scene scene_from(const Scenario& s) {
  sim::Scene scene;
  auto check = [&](sim::SceneResult r, const char* what) {
    if (r != sim::SceneResult::ok) {
      throw ConfigError(
          s.source + ": scene: " + what +
          (r == sim::SceneResult::full ? " exceeds the simulator's capacity" : " is invalid"));
    }
  };
  check(scene.set_cube({s.cube_center, s.cube_edge, s.cube_yaw}), "cube");
  for (const ScenarioPoint& p : s.points) {
    check(scene.add_point_obstacle({p.x, p.y}), "point obstacle");
  }
  for (const ScenarioCylinder& c : s.cylinders) {
    check(scene.add_cylinder({c.x, c.y, c.radius, c.height}), "cylinder");
  }
  return scene;
}

LockstepRig::LockstepRig(const OrbitdConfig& cfg, const control::RobotModel& model,
                         const Scenario& sc, OperatorSource* operator_source, SimClock clock,
                         ExternalDrives drives)
    : model_(model),
      params_(scenario_params(cfg, model, sc)),
      simulator_(model, scenario_sim_config(cfg, sc), scene_from(sc)),
      arm_(simulator_),
      base_(simulator_),
      wrist_(simulator_),
      object_config_(object_estimator_config_from(cfg)),
      wrist_object_(wrist_, object_config_),
      scanner_(simulator_),
      clock_(make_clock(simulator_, clock)),
      operator_(sc, clock_->now_ns()),
      period_ns_(static_cast<std::int64_t>(std::llround(sc.period * 1e9))),
      cycles_(cycle_count(sc.duration, sc.period)),
      t0_ns_(clock_->now_ns()) {
  OperatorSource& op = operator_source != nullptr ? *operator_source : operator_;
  hal::Arm* arm = &arm_;
  hal::Base* base = &base_;
  if (drives.arm != nullptr && drives.base != nullptr) {
    mirrored_arm_ = std::make_unique<MirroredArm>(*drives.arm, simulator_);
    mirrored_base_ = std::make_unique<MirroredBase>(*drives.base, simulator_);
    arm = mirrored_arm_.get();
    base = mirrored_base_.get();
  }
  if (drives.wrist != nullptr) {
    external_wrist_ = std::make_unique<ObjectPointSensorOnCycleClock>(*drives.wrist, *clock_);
  }
  if (drives.scanner != nullptr) {
    external_scanner_ = std::make_unique<RangeSensorOnCycleClock>(*drives.scanner, *clock_);
  }
  hal::ObjectPointSensor& wrist = external_wrist_ ? *external_wrist_ : wrist_object_;
  hal::RangeSensor& scanner = external_scanner_ ? *external_scanner_ : scanner_;
  cycle_ = std::make_unique<Cycle>(model_, params_,
                                   CycleDevices{*arm, *base, wrist, scanner, *clock_, op},
                                   known_scene(cfg, sc, simulator_.scene()));
  if (!cycle_->start()) {
    throw ConfigError(sc.source + (drives.arm != nullptr
                                       ? ": the drives did not enable (a fault is latched: see "
                                         "the drive flags)"
                                       : ": the simulated drives did not start"));
  }
}

void LockstepRig::step(std::int64_t k) noexcept {
  clock_->sleep_until_ns(t0_ns_ + k * period_ns_);
  cycle_->step();
}

double LockstepRig::true_obstacle_distance() const noexcept {
  return fw::true_obstacle_distance(simulator_.scene(), model_, simulator_.base_pose());
}

double LockstepRig::obstacle_distance_at(const control::BasePose& base) const noexcept {
  return fw::true_obstacle_distance(simulator_.scene(), model_, base);
}

ScenarioSummary run_scenario(const OrbitdConfig& cfg, const control::RobotModel& model,
                             const Scenario& sc, const std::string& log_path) {
  LockstepRig rig(cfg, model, sc);
  std::ofstream log;
  if (!log_path.empty()) {
    log.open(log_path);
    if (!log) {
      throw ConfigError(log_path + ": cannot write the log");
    }
    log.precision(9);
    write_run_log_header(log);
  }

  const RunLogContext context = run_log_context(sc, rig.start_ns());
  ScenarioSummary summary;
  summary.min_true_obstacle_distance = std::numeric_limits<double>::infinity();
  summary.min_camera_altitude = std::numeric_limits<double>::infinity();
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < rig.cycles(); ++k) {
    rig.step(k);
    const CycleRecord& rec = rig.record();
    const double d_true = rig.true_obstacle_distance();
    summary.min_true_obstacle_distance = std::min(summary.min_true_obstacle_distance, d_true);
    summary.min_camera_altitude = std::min(summary.min_camera_altitude, rec.camera_altitude);
    if (rec.control.status != control::qp::Status::optimal) {
      ++summary.non_optimal;
    }
    if (log.is_open()) {
      write_run_log_row(log, rec, context, d_true);
    }
  }
  rig.cycle().stop();
  summary.cycles = rig.cycles();
  summary.simulated_s = static_cast<double>(rig.cycles()) * sc.period;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

}  // namespace orbit::fw
