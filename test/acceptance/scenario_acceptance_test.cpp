// The paper's simulation study (Section V) and our safety scenarios, run in lockstep against the
// simulator exactly as `orbitd --hal sim --scenario FILE --lockstep --log FILE.csv` runs them, and
// judged only from the log, with the acceptance thresholds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "orbit/fw/config.hpp"
#include "orbit/fw/obstacle_memory.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "run_log.hpp"

namespace orbit::fw {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct ScenarioRun {
  OrbitdConfig cfg;
  Scenario scenario;
  test::RunLog log;
};

ScenarioRun run(const std::string& name) {
  const std::string dir = ORBIT_SOURCE_DIR;
  OrbitdConfig cfg = load_config(dir + "/config/orbitd.yaml");
  const control::RobotModel model = robot_model_from_config(cfg);
  Scenario sc = load_scenario(dir + "/config/scenarios/" + name + ".yaml");
  const std::string log_path =
      (std::filesystem::temp_directory_path() / ("orbit_accept_" + name + ".csv")).string();
  run_scenario(cfg, model, sc, log_path);
  return {cfg, sc, test::RunLog(log_path)};
}

// Hard limits, at every cycle: altitude, obstacle distance, joint and base speeds, QP status.
void expect_safety(const ScenarioRun& r) {
  const double speed_tol = 1e-9;
  const double arm_limit = r.cfg.robot.arm_velocity_scale * std::numbers::pi / 2.0;
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    ASSERT_GE(r.log.num(i, "altitude"), r.scenario.z_min) << "row " << i;
    ASSERT_GE(r.log.num(i, "obstacle_dist"), r.scenario.r_r) << "row " << i;
    ASSERT_EQ(r.log.text(i, "qp_status"), "optimal") << "row " << i;
    for (const char* q : {"qd1", "qd2", "qd3", "qd4", "qd5"}) {
      ASSERT_LE(std::abs(r.log.num(i, q)), arm_limit + speed_tol) << q << " row " << i;
    }
    ASSERT_LE(std::abs(r.log.num(i, "vx")), r.cfg.robot.base_max_velocity.vx + speed_tol);
    ASSERT_LE(std::abs(r.log.num(i, "vy")), r.cfg.robot.base_max_velocity.vy + speed_tol);
    ASSERT_LE(std::abs(r.log.num(i, "wz")), r.cfg.robot.base_max_velocity.wz + speed_tol);
  }
}

// The orbit tasks: distance outside r_d steps, view and roll after the start-up transient,
// and the operator's velocity tracked within 10 % RMS of the command amplitude. Rows before
// first_row are not judged (an estimated pivot: there is no r before the object is seen).
void expect_orbit_tracking(const ScenarioRun& r, double r_tol, double view_tol_deg,
                           std::size_t first_row = 0) {
  const auto t = r.log.column("t");
  const auto rr = r.log.column("r");
  const auto rd = r.log.column("r_d");
  std::vector<double> step_times;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (std::abs(rd[i] - rd[i - 1]) > 1e-3) step_times.push_back(t[i]);
  }
  double worst_r = 0.0, worst_view = 0.0, worst_roll = 0.0;
  double sq = 0.0, amplitude = 0.0;
  int tracked = 0;
  for (std::size_t i = first_row; i < t.size(); ++i) {
    const bool after_step = std::any_of(step_times.begin(), step_times.end(),
                                        [&](double s) { return t[i] >= s && t[i] - s <= 1.5; });
    if (!after_step) worst_r = std::max(worst_r, std::abs(rr[i] - rd[i]));
    if (t[i] >= 2.0) worst_view = std::max(worst_view, r.log.num(i, "view_err"));
    if (t[i] >= 1.0) worst_roll = std::max(worst_roll, std::abs(r.log.num(i, "roll_err")));
    const double cy = r.log.num(i, "cmd_vy"), cz = r.log.num(i, "cmd_vz");
    amplitude = std::max({amplitude, std::abs(cy), std::abs(cz)});
    if (t[i] < 2.0) continue;  // the start-up transient removes the initial view error
    const double ey = r.log.num(i, "ee_vy") - cy, ez = r.log.num(i, "ee_vz") - cz;
    sq += ey * ey + ez * ez;
    ++tracked;
  }
  EXPECT_LE(worst_r, r_tol);
  EXPECT_LE(worst_view, view_tol_deg * kDeg);
  EXPECT_LE(worst_roll, 0.01);
  ASSERT_GT(amplitude, 0.0);
  ASSERT_GT(tracked, 0);
  EXPECT_LE(std::sqrt(sq / tracked), 0.10 * amplitude);
}

// Bearing of the base from the cube, unwrapped, from the first to the last row.
double base_bearing_turned(const ScenarioRun& r) {
  const Eigen::Vector2d c = r.scenario.cube_center.head<2>();
  double turned = 0.0;
  double prev = std::atan2(r.log.num(0, "y") - c.y(), r.log.num(0, "x") - c.x());
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    const double a = std::atan2(r.log.num(i, "y") - c.y(), r.log.num(i, "x") - c.x());
    turned += std::remainder(a - prev, 2.0 * std::numbers::pi);
    prev = a;
  }
  return turned;
}

TEST(ScenarioAcceptance, PaperCase1OrbitSidewaysWithRdSteps) {
  const ScenarioRun r = run("paper_case1");
  EXPECT_GE(r.log.num(0, "view_err"), 10.0 * kDeg);  // starts with an orientation error
  expect_safety(r);
  expect_orbit_tracking(r, 0.02, 2.0);
}

// The same orbit about the estimated pivot: the pivot is the surface point the wrist estimator
// sees on the cube's front face (x = 0.9 m), it stays on that face within 1 cm as the camera swings
// +-30 degrees around it (the estimator's hysteresis holds it), and the orbit meets case 1's
// tolerances about it.
TEST(ScenarioAcceptance, EstimatedPivotOrbitsTheSeenSurface) {
  const ScenarioRun r = run("estimated_pivot");
  expect_safety(r);
  std::size_t first = r.log.size();
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    if (r.log.num(i, "object_lost") == 0.0) {
      first = std::min(first, i);
      const double face_x = r.scenario.cube_center.x() - 0.5 * r.scenario.cube_edge;
      ASSERT_NEAR(r.log.num(i, "pivot_x"), face_x, 0.01) << "row " << i;
      ASSERT_LE(std::abs(r.log.num(i, "pivot_y") - r.scenario.cube_center.y()),
                0.5 * r.scenario.cube_edge)
          << "row " << i;
      ASSERT_EQ(r.log.num(i, "pivot_estimated"), 1.0);
    }
  }
  // The first depth frame (30 Hz) is in within a few frames, and the object is never lost again.
  ASSERT_LT(r.log.num(first, "t"), 0.2);
  for (std::size_t i = first; i < r.log.size(); ++i) {
    ASSERT_EQ(r.log.num(i, "object_lost"), 0.0) << "row " << i;
  }
  expect_orbit_tracking(r, 0.02, 2.0, first);
}

TEST(ScenarioAcceptance, PaperCase2OrbitUpwards) {
  const ScenarioRun r = run("paper_case2");
  EXPECT_GE(r.log.num(0, "view_err"), 10.0 * kDeg);
  expect_safety(r);
  expect_orbit_tracking(r, 0.02, 2.0);
}

TEST(ScenarioAcceptance, FullCircleAroundTheObject) {
  const ScenarioRun r = run("orbit_full_circle");
  expect_safety(r);
  double worst_r = 0.0, worst_view = 0.0;
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    if (r.log.num(i, "t") < 2.0) continue;
    worst_r = std::max(worst_r, std::abs(r.log.num(i, "r") - r.log.num(i, "r_d")));
    worst_view = std::max(worst_view, r.log.num(i, "view_err"));
  }
  EXPECT_LE(worst_r, 0.03);
  EXPECT_LE(worst_view, 3.0 * kDeg);
  // The base went around the object: its bearing from the cube turned by a full circle.
  EXPECT_GE(std::abs(base_bearing_turned(r)), 2.0 * std::numbers::pi);
}

// Safety scenarios: the bound holds at every cycle, the robot gets to it, and it keeps doing
// what it still may (the other channel is still tracked along the bound).

TEST(ScenarioAcceptance, FloorBoundHoldsAndTheOrbitSlidesAlongIt) {
  const ScenarioRun r = run("safety_floor");
  expect_safety(r);
  double lowest = 1e9;
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    const double z = r.log.num(i, "min_point_altitude");  // camera and fingertips
    ASSERT_GE(z, r.scenario.z_min) << "row " << i;
    lowest = std::min(lowest, z);
    // On the floor bound the sideways command is still carried out (10 % of 0.05 m/s).
    const double t = r.log.num(i, "t");
    if (t >= 10.0 && t <= 18.0) {
      ASSERT_NEAR(r.log.num(i, "ee_vy"), r.log.num(i, "cmd_vy"), 0.005) << "t " << t;
    }
  }
  EXPECT_LE(lowest, r.scenario.z_min + 0.01);  // it went down to the floor bound
}

TEST(ScenarioAcceptance, ObstacleBoundHoldsAndTheOrbitGoesOn) {
  const ScenarioRun r = run("safety_obstacle");
  expect_safety(r);
  double nearest = 1e9;
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    nearest = std::min(nearest, r.log.num(i, "obstacle_dist"));
  }
  // The base really was held off by the obstacle, not earlier: the scan memory offers each
  // cluster as a circle covering it (conservative by design: up to max_radius plus half the ray
  // gap beyond the surface), so the bound is met within that and 1 cm (0.174 m against r_r 0.15
  // in this run).
  const ObstacleMemoryConfig memory;
  EXPECT_LE(nearest, r.scenario.r_r + memory.max_radius + 0.01);
  EXPECT_GE(std::abs(base_bearing_turned(r)), 45.0 * kDeg);  // and the orbit went on past it
}

TEST(ScenarioAcceptance, JointLimitHolds) {
  const ScenarioRun r = run("safety_joint_limit");
  expect_safety(r);
  // Joint 5, the only joint that rolls the camera about its optical axis, runs into its limit
  // (URDF [0, 5.8469] less the margin) and never past it.
  const double margin = r.cfg.safety.joint_limit_margin;
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    const double q5 = r.log.num(i, "q5");
    ASSERT_LE(q5, 5.8469);
    ASSERT_GE(q5, 0.0);
    lo = std::min(lo, q5);
    hi = std::max(hi, q5);
  }
  EXPECT_TRUE(lo < margin + 0.01 || hi > 5.8469 - margin - 0.01) << lo << " " << hi;
}

TEST(ScenarioAcceptance, ObjectTooCloseBoundHolds) {
  const ScenarioRun r = run("safety_object_close");
  expect_safety(r);
  const double r_min_obj = r.cfg.safety.sensor_object_min_distance;
  double closest = 1e9;
  for (std::size_t i = 0; i < r.log.size(); ++i) closest = std::min(closest, r.log.num(i, "r"));
  EXPECT_GE(closest, r_min_obj - 1e-3);
  EXPECT_LE(closest, r_min_obj + 0.01);
}

}  // namespace
}  // namespace orbit::fw
