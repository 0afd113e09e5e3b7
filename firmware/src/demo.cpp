// The scripted simulator demo: reference motion, lockstep loop, CSV log.
#include "orbit/fw/demo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/control/whole_body.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/sim/lockstep_clock.hpp"
#include "orbit/sim/sim_arm.hpp"
#include "orbit/sim/sim_base.hpp"
#include "orbit/sim/sim_range_sensors.hpp"
#include "orbit/sim/simulator.hpp"

namespace orbit::fw {
namespace {

using control::kArmJoints;

// Distinct periods so the joints do not move in lockstep; the base turns slowly left and right.
constexpr std::array<double, kArmJoints> kJointPeriod = {10.0, 12.0, 9.0, 8.0, 6.0};  // s
constexpr double kAmplitudeFraction = 0.25;    // of each joint's half range
constexpr double kMaxAmplitudeFraction = 0.8;  // of the room between the centre and its limits
// Centre pose: joints 1 and 5 mid-range; 2, 3, 4 lean the arm forward so the camera (at about
// 0.42 m) looks ~30 degrees down at the floor ahead (checked with arm_forward_kinematics).
constexpr double kMidRange = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<double, kArmJoints> kCenterPose = {kMidRange, 1.6, -2.2, 3.1, kMidRange};
constexpr std::int64_t kSubstepNs = 1'000'000;  // simulator integration step

// Quintic smootherstep over `ramp` seconds: value and first and second time derivatives. Its
// first two derivatives vanish at both ends, so velocity and acceleration start from zero and join
// the sine without a kink.
struct Ramp {
  double s, ds, dds;
};
Ramp ramp_at(double t, double ramp) noexcept {
  if (t >= ramp) {
    return {1.0, 0.0, 0.0};
  }
  if (t <= 0.0) {
    return {0.0, 0.0, 0.0};
  }
  const double u = t / ramp;
  const double v = 1.0 - u;
  return {u * u * u * (10.0 - 15.0 * u + 6.0 * u * u), 30.0 * u * u * v * v / ramp,
          60.0 * u * v * (1.0 - 2.0 * u) / (ramp * ramp)};
}
// Peaks of |s'| and |s''| (at u = 1/2 and u = (3 - sqrt 3) / 6).
constexpr double kRampPeakDs = 1.875;    // times 1/ramp
constexpr double kRampPeakDds = 5.7735;  // times 1/ramp^2 (10 / sqrt 3, rounded up)

// A static scene: the paper's 0.2 m cube at the centre of the base's circle, so the wrist camera
// sees it when it swings past, and a few pillars and a point obstacle outside the circle for the
// scanner.
sim::Scene demo_scene(double orbit_radius) {
  const double r = orbit_radius;
  sim::Scene scene;
  bool ok = scene.set_cube({Eigen::Vector3d(r, 0.0, 0.1), 0.2, 0.3}) == sim::SceneResult::ok;
  ok = ok && scene.add_cylinder({-1.0, 0.5, 0.15, sim::kInfiniteHeight}) == sim::SceneResult::ok;
  ok = ok && scene.add_cylinder({r, r + 1.2, 0.10, 1.0}) == sim::SceneResult::ok;
  ok = ok && scene.add_cylinder({2.0 * r + 0.9, -1.0, 0.20, sim::kInfiniteHeight}) ==
                 sim::SceneResult::ok;
  ok = ok && scene.add_point_obstacle({r, -r - 1.0}) == sim::SceneResult::ok;
  if (!ok) {
    throw std::logic_error("demo scene does not fit the scene capacities");
  }
  return scene;
}

double nearest_range(const hal::RangeReading& r) noexcept {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < r.count; ++i) {
    const hal::RangeRay& ray = r.rays[static_cast<std::size_t>(i)];
    if (ray.valid && std::isfinite(ray.range) && !(ray.range >= best)) {
      best = ray.range;
    }
  }
  return best;
}

void check(hal::IoResult r, const char* what, double t) {
  if (r != hal::IoResult::ok && r != hal::IoResult::stale) {
    throw std::runtime_error(std::string("demo: ") + what + " failed at t = " + std::to_string(t) +
                             " s (IoResult " + std::to_string(static_cast<int>(r)) + ")");
  }
}

class CsvLog {
 public:
  explicit CsvLog(const std::string& path) {
    if (path.empty()) {
      return;
    }
    file_.reset(std::fopen(path.c_str(), "w"));
    if (!file_) {
      throw std::runtime_error("demo: cannot open the log file " + path);
    }
  }
  bool enabled() const { return file_ != nullptr; }
  void text(const char* s) {
    if (file_) {
      std::fputs(s, file_.get());
    }
  }
  void value(double v, bool first = false) {
    if (file_) {
      std::fprintf(file_.get(), first ? "%.9g" : ",%.9g", v);
    }
  }
  void end_row() {
    if (file_) {
      std::fputc('\n', file_.get());
    }
  }
  void close(const std::string& path) {
    if (file_ && std::fclose(file_.release()) != 0) {
      throw std::runtime_error("demo: error writing the log file " + path);
    }
  }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> file_;
};

std::string csv_header() {
  std::string h = "t";
  const auto group = [&h](const char* prefix) {
    for (int i = 1; i <= kArmJoints; ++i) {
      h += std::string(",") + prefix + std::to_string(i);
    }
  };
  group("q");
  group("qd_cmd");
  group("qd");
  group("q_ref");
  h += ",base_x,base_y,base_theta,base_vx_cmd,base_vy_cmd,base_wz_cmd,base_vx,base_vy,base_wz";
  h += ",cam_x,cam_y,cam_z,wrist_depth,scan_min\n";
  return h;
}

}  // namespace

DemoScript make_demo_script(const control::RobotModel& model, const OrbitdConfig& cfg) {
  DemoScript d;
  const Ramp peak{1.0, kRampPeakDs / d.ramp, kRampPeakDds / (d.ramp * d.ramp)};  // |s|, |s'|, |s''|
  for (int i = 0; i < kArmJoints; ++i) {
    const control::ArmJointModel& j = model.arm.joints[static_cast<std::size_t>(i)];
    const double pose = kCenterPose[static_cast<std::size_t>(i)];
    const double c = std::isnan(pose) ? 0.5 * (j.lower + j.upper) : pose;
    const double room = std::min(c - j.lower, j.upper - c) - cfg.safety.joint_limit_margin;
    if (!(room > 0.0)) {
      throw ConfigError(cfg.source +
                        ":1: safety.joint_limit_margin: leaves the demo no room for joint " +
                        std::to_string(i + 1));
    }
    const double v_cap = cfg.robot.arm_velocity_scale * j.max_velocity;
    const double a_cap = cfg.robot.arm_max_acceleration[static_cast<std::size_t>(i)];
    double amp =
        std::min(kAmplitudeFraction * 0.5 * (j.upper - j.lower), kMaxAmplitudeFraction * room);
    double w = 2.0 * std::numbers::pi / kJointPeriod[static_cast<std::size_t>(i)];
    // |qd| <= A (w + s'), |qdd| <= A (w^2 + 2 w s' + s''): shrink w, then A, until both are at
    // most half the caps. Bounded: at most 200 shrink steps.
    for (int k = 0; k < 200; ++k) {
      const bool v_ok = amp * (w + peak.ds) <= 0.5 * v_cap;
      const bool a_ok = amp * (w * w + 2.0 * w * peak.ds + peak.dds) <= 0.5 * a_cap;
      if (v_ok && a_ok) {
        break;
      }
      if (k % 2 == 0) {
        w *= 0.9;
      } else {
        amp *= 0.9;
      }
    }
    d.center[i] = c;
    d.amplitude[i] = amp;
    d.omega[i] = w;
    d.velocity_cap[i] = v_cap;
  }
  // The base script must respect the configured limits (it does with the shipped values); vy and
  // wz shrink together so the circle keeps its radius.
  const double k = std::min({1.0, 0.5 * cfg.robot.base_max_velocity.vy / d.vy0,
                             0.5 * cfg.robot.base_max_velocity.wz / -d.wz0});
  d.vy0 *= k;
  d.wz0 *= k;
  return d;
}

DemoReference demo_reference(const DemoScript& d, double t) noexcept {
  const Ramp r = ramp_at(t, d.ramp);
  DemoReference ref;
  for (int i = 0; i < kArmJoints; ++i) {
    const double sn = std::sin(d.omega[i] * t);
    const double cs = std::cos(d.omega[i] * t);
    ref.q[i] = d.center[i] + d.amplitude[i] * sn * r.s;
    ref.qd[i] = d.amplitude[i] * (d.omega[i] * cs * r.s + sn * r.ds);
  }
  ref.base = control::BaseTwist(0.0, d.vy0 * r.s, d.wz0 * r.s);
  return ref;
}

DemoSummary run_demo(const OrbitdConfig& cfg, const control::RobotModel& model, double duration,
                     const std::string& log_path) {
  const DemoScript script = make_demo_script(model, cfg);
  sim::SimConfig sim_cfg = sim_config_from(cfg);
  sim_cfg.initial_q = script.center;

  sim::Simulator simulator(model, sim_cfg, demo_scene(script.orbit_radius()));
  sim::LockstepClock clock(simulator, kSubstepNs);
  sim::SimArm arm(simulator);
  sim::SimBase base(simulator);
  sim::SimWristDepth wrist(simulator);
  sim::SimBaseScanner scanner(simulator);

  CsvLog log(log_path);
  log.text(csv_header().c_str());

  const auto period_ns = static_cast<std::int64_t>(std::llround(cfg.loop.period * 1e9));
  const auto cycles = static_cast<std::int64_t>(std::llround(duration / cfg.loop.period));
  const std::int64_t t0_ns = clock.now_ns();

  check(arm.enable(true), "arm enable", 0.0);
  check(base.enable(true), "base enable", 0.0);

  hal::ArmFeedback arm_fb;
  hal::BaseFeedback base_fb;
  auto wrist_reading = std::make_unique<hal::RangeReading>();  // large: keep off the stack
  auto scan_reading = std::make_unique<hal::RangeReading>();
  control::ArmWorkspace ws;
  DemoSummary summary;
  double wrist_depth = std::numeric_limits<double>::quiet_NaN();
  double scan_min = std::numeric_limits<double>::quiet_NaN();

  for (std::int64_t k = 0; k < cycles; ++k) {
    clock.sleep_until_ns(t0_ns + k * period_ns);
    const double t = static_cast<double>(k) * cfg.loop.period;

    check(arm.read(arm_fb), "arm read", t);
    check(base.read(base_fb), "base read", t);
    if (wrist.read(*wrist_reading) == hal::IoResult::ok) {
      const hal::RangeRay& axis = wrist_reading->rays[0];
      wrist_depth = axis.valid ? axis.range : std::numeric_limits<double>::quiet_NaN();
    }
    if (scanner.read(*scan_reading) == hal::IoResult::ok) {
      scan_min = nearest_range(*scan_reading);
    }

    control::ArmVector q;
    control::ArmVector qd;
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = arm_fb.position[static_cast<std::size_t>(i)];
      qd[i] = arm_fb.velocity[static_cast<std::size_t>(i)];
    }

    const DemoReference ref = demo_reference(script, t);
    std::array<double, hal::kArmJointCount> cmd{};
    for (int i = 0; i < kArmJoints; ++i) {
      const double v = ref.qd[i] + script.k_track * (ref.q[i] - q[i]);
      cmd[static_cast<std::size_t>(i)] =
          std::clamp(v, -script.velocity_cap[i], script.velocity_cap[i]);
    }
    check(arm.write_velocity(cmd), "arm write", t);
    check(base.write_twist(ref.base[0], ref.base[1], ref.base[2]), "base write", t);

    control::arm_forward_kinematics(model.arm, q, ws);
    const control::BasePose pose{base_fb.x, base_fb.y, base_fb.theta};
    const Eigen::Vector3d cam =
        control::base_link_in_world(pose, model.base_link_height) * ws.camera.translation();

    summary.max_joint_speed = std::max(summary.max_joint_speed, qd.cwiseAbs().maxCoeff());
    if (t >= script.ramp) {
      summary.max_tracking_error =
          std::max(summary.max_tracking_error, (ref.q - q).cwiseAbs().maxCoeff());
    }

    if (log.enabled()) {
      log.value(t, true);
      for (int i = 0; i < kArmJoints; ++i) {
        log.value(q[i]);
      }
      for (int i = 0; i < kArmJoints; ++i) {
        log.value(cmd[static_cast<std::size_t>(i)]);
      }
      for (int i = 0; i < kArmJoints; ++i) {
        log.value(qd[i]);
      }
      for (int i = 0; i < kArmJoints; ++i) {
        log.value(ref.q[i]);
      }
      for (double v :
           {base_fb.x, base_fb.y, base_fb.theta, ref.base[0], ref.base[1], ref.base[2], base_fb.vx,
            base_fb.vy, base_fb.wz, cam.x(), cam.y(), cam.z(), wrist_depth, scan_min}) {
        log.value(v);
      }
      log.end_row();
    }
    summary.cycles = k + 1;
  }
  summary.duration = static_cast<double>(summary.cycles) * cfg.loop.period;

  check(arm.write_velocity({}), "arm stop", summary.duration);
  check(base.write_twist(0.0, 0.0, 0.0), "base stop", summary.duration);
  arm.enable(false);
  base.enable(false);
  log.close(log_path);
  return summary;
}

}  // namespace orbit::fw
