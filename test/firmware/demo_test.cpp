// The orbitd demo: its scripted reference respects the limits it promises, and its CSV log (run
// in-process here, and from the orbitd executable by the CTest entry OrbitdDemoLog.*) has the
// documented header, one row per cycle, finite values and joint angles inside the URDF limits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/control/whole_body.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/demo.hpp"
#include "orbit/fw/sim_setup.hpp"

namespace orbit::fw {
namespace {

namespace fs = std::filesystem;

const std::string kConfig = std::string(ORBIT_SOURCE_DIR) + "/config/orbitd.yaml";

const char* const kHeader =
    "t,q1,q2,q3,q4,q5,qd_cmd1,qd_cmd2,qd_cmd3,qd_cmd4,qd_cmd5,qd1,qd2,qd3,qd4,qd5,"
    "q_ref1,q_ref2,q_ref3,q_ref4,q_ref5,base_x,base_y,base_theta,base_vx_cmd,base_vy_cmd,"
    "base_wz_cmd,base_vx,base_vy,base_wz,cam_x,cam_y,cam_z,wrist_depth,scan_min";

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

// Returns the header line verbatim in header_line.
Csv read_csv(const std::string& path, std::string& header_line) {
  Csv csv;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::getline(in, header_line);
  csv.header = split(header_line);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    for (const std::string& cell : split(line)) row.push_back(std::strtod(cell.c_str(), nullptr));
    EXPECT_EQ(row.size(), csv.header.size()) << "row " << csv.rows.size() + 1;
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

// The checks the brief asks of a demo log, against the config and the URDF model.
void check_log(const std::string& path, double duration) {
  const OrbitdConfig cfg = load_config(kConfig);
  const control::RobotModel model = robot_model_from_config(cfg);
  std::string header_line;
  const Csv csv = read_csv(path, header_line);
  EXPECT_EQ(header_line, kHeader);
  ASSERT_EQ(csv.rows.size(), static_cast<std::size_t>(std::llround(duration / cfg.loop.period)));

  const int t_col = csv.col("t");
  const int depth_col = csv.col("wrist_depth");
  const int scan_col = csv.col("scan_min");
  int depth_valid = 0;
  int scan_valid = 0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const std::vector<double>& r = csv.rows[k];
    EXPECT_NEAR(r[t_col], static_cast<double>(k) * cfg.loop.period, 1e-9) << "row " << k;
    for (std::size_t c = 0; c < r.size(); ++c) {
      // NaN means "no valid return" and is allowed only in the two range columns.
      if (static_cast<int>(c) == depth_col || static_cast<int>(c) == scan_col) continue;
      ASSERT_TRUE(std::isfinite(r[c])) << csv.header[c] << " at row " << k;
    }
    depth_valid += std::isfinite(r[depth_col]) ? 1 : 0;
    scan_valid += std::isfinite(r[scan_col]) ? 1 : 0;
    for (int i = 0; i < control::kArmJoints; ++i) {
      const control::ArmJointModel& j = model.arm.joints[static_cast<std::size_t>(i)];
      const double q = r[csv.col("q" + std::to_string(i + 1))];
      EXPECT_GE(q, j.lower + cfg.safety.joint_limit_margin) << "q" << i + 1 << " row " << k;
      EXPECT_LE(q, j.upper - cfg.safety.joint_limit_margin) << "q" << i + 1 << " row " << k;
      const double cap = cfg.robot.arm_velocity_scale * j.max_velocity;
      EXPECT_LE(std::abs(r[csv.col("qd_cmd" + std::to_string(i + 1))]), cap + 1e-12);
      EXPECT_LE(std::abs(r[csv.col("qd" + std::to_string(i + 1))]), cap + 1e-12);
    }
    EXPECT_LE(std::abs(r[csv.col("base_vx")]), cfg.robot.base_max_velocity.vx);
    EXPECT_LE(std::abs(r[csv.col("base_vy")]), cfg.robot.base_max_velocity.vy);
    EXPECT_LE(std::abs(r[csv.col("base_wz")]), cfg.robot.base_max_velocity.wz);
    if (!std::isfinite(r[depth_col])) continue;
    EXPECT_GE(r[depth_col], cfg.sensors.wrist_depth.range_min);
    EXPECT_LE(r[depth_col], cfg.sensors.wrist_depth.range_max);
  }
  // The scene is set up so both sensors see something most of the time.
  EXPECT_GT(depth_valid, static_cast<int>(csv.rows.size()) / 2);
  EXPECT_GT(scan_valid, static_cast<int>(csv.rows.size()) / 2);

  // The camera columns are FK of the logged q on the logged base pose (an independent recompute
  // through the same kinematics would be circular; this checks the logging and the frame chain).
  const std::vector<double>& last = csv.rows.back();
  control::ArmVector q;
  for (int i = 0; i < control::kArmJoints; ++i) q[i] = last[csv.col("q" + std::to_string(i + 1))];
  control::ArmWorkspace ws;
  control::arm_forward_kinematics(model.arm, q, ws);
  const control::BasePose pose{last[csv.col("base_x")], last[csv.col("base_y")],
                               last[csv.col("base_theta")]};
  const Eigen::Vector3d cam =
      control::base_link_in_world(pose, model.base_link_height) * ws.camera.translation();
  EXPECT_NEAR(last[csv.col("cam_x")], cam.x(), 1e-6);
  EXPECT_NEAR(last[csv.col("cam_y")], cam.y(), 1e-6);
  EXPECT_NEAR(last[csv.col("cam_z")], cam.z(), 1e-6);
}

class TempFile {
 public:
  explicit TempFile(const std::string& stem)
      : path_(fs::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + "_" +
                                           std::to_string(counter_++) + ".csv")) {}
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  std::string str() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(OrbitdDemoScript, ReferenceStaysInsideLimitsAndUnderHalfTheCaps) {
  const OrbitdConfig cfg = load_config(kConfig);
  const control::RobotModel model = robot_model_from_config(cfg);
  const DemoScript script = make_demo_script(model, cfg);
  // Sampled every 1 ms over 60 s; velocity by the analytic derivative, checked against a
  // central difference of q so a wrong derivative cannot hide.
  const double h = 1e-6;
  for (double t = 0.0; t <= 60.0; t += 0.001) {
    const DemoReference r = demo_reference(script, t);
    const DemoReference rp = demo_reference(script, t + h);
    const DemoReference rm = demo_reference(script, t - h);
    for (int i = 0; i < control::kArmJoints; ++i) {
      const control::ArmJointModel& j = model.arm.joints[static_cast<std::size_t>(i)];
      ASSERT_GE(r.q[i], j.lower + cfg.safety.joint_limit_margin) << "joint " << i + 1 << " t " << t;
      ASSERT_LE(r.q[i], j.upper - cfg.safety.joint_limit_margin) << "joint " << i + 1 << " t " << t;
      ASSERT_LE(std::abs(r.qd[i]), 0.5 * cfg.robot.arm_velocity_scale * j.max_velocity + 1e-12);
      if (t > h) {
        ASSERT_NEAR(r.qd[i], (rp.q[i] - rm.q[i]) / (2 * h), 1e-6) << "t " << t;
      }
    }
    ASSERT_LE(std::abs(r.base[0]), 0.5 * cfg.robot.base_max_velocity.vx);
    ASSERT_LE(std::abs(r.base[1]), 0.5 * cfg.robot.base_max_velocity.vy);
    ASSERT_LE(std::abs(r.base[2]), 0.5 * cfg.robot.base_max_velocity.wz);
  }
  // Starts from rest, moves afterwards.
  const DemoReference r0 = demo_reference(script, 0.0);
  EXPECT_EQ(r0.qd.norm(), 0.0);
  EXPECT_EQ(r0.base.norm(), 0.0);
  EXPECT_GT(script.amplitude.minCoeff(), 0.05);
}

TEST(OrbitdDemo, LogHasHeaderOneRowPerCycleFiniteValuesAndJointsInLimits) {
  const OrbitdConfig cfg = load_config(kConfig);
  const control::RobotModel model = robot_model_from_config(cfg);
  const TempFile log("orbitd_demo");
  const DemoSummary s = run_demo(cfg, model, 3.0, log.str());
  EXPECT_EQ(s.cycles, 750);
  EXPECT_NEAR(s.duration, 3.0, 1e-12);
  check_log(log.str(), 3.0);
}

TEST(OrbitdDemo, ArmTracksTheScriptAndTheBaseCirclesTheCube) {
  const OrbitdConfig cfg = load_config(kConfig);
  const control::RobotModel model = robot_model_from_config(cfg);
  const TempFile log("orbitd_demo_track");
  const DemoSummary s = run_demo(cfg, model, 20.0, log.str());
  // The tracking loop (k = 2/s) plus a 20 ms lag on a sine of at most ~0.2 rad/s: millirad.
  EXPECT_LT(s.max_tracking_error, 0.01);
  EXPECT_GT(s.max_joint_speed, 0.05);
  std::string header_line;
  const Csv csv = read_csv(log.str(), header_line);
  const DemoScript script = make_demo_script(model, cfg);
  // vy and wz are commanded in a fixed ratio and every wheel goes through the same linear lag,
  // so the instantaneous centre of rotation stays orbit_radius ahead: base_link stays on the
  // circle around the cube (the simulator integrates each step's arc exactly) and faces it.
  const double R = script.orbit_radius();
  EXPECT_NEAR(R, 1.25, 1e-12);
  double swept = 0.0;
  for (const auto& r : csv.rows) {
    const double dx = R - r[csv.col("base_x")];
    const double dy = -r[csv.col("base_y")];
    ASSERT_NEAR(std::hypot(dx, dy), R, 1e-6);
    const double theta = r[csv.col("base_theta")];
    ASSERT_NEAR(std::cos(theta) * dx + std::sin(theta) * dy, R, 1e-6);  // heading at the cube
    swept = -theta;
  }
  EXPECT_GT(swept, 1.0);  // rad around the cube in 20 s
}

TEST(OrbitdDemo, IsDeterministic) {
  const OrbitdConfig cfg = load_config(kConfig);
  const control::RobotModel model = robot_model_from_config(cfg);
  const TempFile a("orbitd_demo_a");
  const TempFile b("orbitd_demo_b");
  run_demo(cfg, model, 1.0, a.str());
  run_demo(cfg, model, 1.0, b.str());
  EXPECT_EQ(slurp(a.str()), slurp(b.str()));
}

TEST(OrbitdDemo, UnwritableLogIsAnError) {
  const OrbitdConfig cfg = load_config(kConfig);
  const control::RobotModel model = robot_model_from_config(cfg);
  EXPECT_THROW(run_demo(cfg, model, 0.1, "/nonexistent_dir_orbit/x.csv"), std::runtime_error);
}

// Run by CTest after the orbitd executable wrote its log (ORBIT_DEMO_LOG, ORBIT_DEMO_DURATION);
// excluded from gtest discovery.
TEST(OrbitdDemoLog, ExecutableLogIsValid) {
  const char* path = std::getenv("ORBIT_DEMO_LOG");
  const char* duration = std::getenv("ORBIT_DEMO_DURATION");
  ASSERT_NE(path, nullptr) << "set ORBIT_DEMO_LOG";
  ASSERT_NE(duration, nullptr) << "set ORBIT_DEMO_DURATION";
  check_log(path, std::strtod(duration, nullptr));
}

}  // namespace
}  // namespace orbit::fw
