// The issue-2 demo: no controller yet, a scripted smooth motion run on the simulator in lockstep
// and logged one CSV row per cycle. It exercises the whole chain the later control loop uses
// (config -> model -> simulator -> HAL devices -> kinematics -> log).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "orbit/control/robot_model.hpp"
#include "orbit/control/types.hpp"
#include "orbit/fw/config.hpp"

namespace orbit::fw {

// Scripted reference: every joint q_i(t) = c_i + A_i sin(w_i t) s(t) around a pose that leans
// the arm forward with the wrist camera looking ~30 degrees down at the floor ahead; the base
// twist (0, vy0, wz0) s(t) strafes left while turning right, so base_link circles the point
// orbit_radius = -vy0 / wz0 ahead of its start (where the demo scene puts the cube), facing it:
// the base-level version of "orbit object". s is the quintic smootherstep 0 -> 1 over `ramp`
// seconds, so everything starts from rest without an acceleration jump. make_demo_script chooses
// A_i and w_i so |q - c| <= A stays inside the limits minus safety.joint_limit_margin and the
// reference's peak joint speed and acceleration are at most half the configured caps (scale * URDF
// velocity limit, robot.arm_max_acceleration).
struct DemoScript {
  control::ArmVector center = control::ArmVector::Zero();        // rad
  control::ArmVector amplitude = control::ArmVector::Zero();     // rad
  control::ArmVector omega = control::ArmVector::Zero();         // rad/s
  control::ArmVector velocity_cap = control::ArmVector::Zero();  // rad/s, scale * URDF limit
  double ramp = 4.0;                                             // s
  double vy0 = 0.10, wz0 = -0.08;  // m/s, rad/s: a circle of radius 1.25 m
  double k_track = 2.0;            // 1/s, joint position feedback around the scripted velocity
  double orbit_radius() const noexcept { return -vy0 / wz0; }  // m
};

struct DemoReference {
  control::ArmVector q = control::ArmVector::Zero();
  control::ArmVector qd = control::ArmVector::Zero();
  control::BaseTwist base = control::BaseTwist::Zero();
};

DemoScript make_demo_script(const control::RobotModel& model, const OrbitdConfig& cfg);
DemoReference demo_reference(const DemoScript& script, double t) noexcept;

struct DemoSummary {
  std::int64_t cycles = 0;
  double duration = 0.0;            // s, simulated
  double max_joint_speed = 0.0;     // rad/s, measured
  double max_tracking_error = 0.0;  // rad, |q_ref - q| after the ramp
};

// Runs `duration` seconds of simulated time at cfg.loop.period, writing the CSV to log_path
// (nothing if empty). Throws ConfigError / std::runtime_error on set-up or device errors.
DemoSummary run_demo(const OrbitdConfig& cfg, const control::RobotModel& model, double duration,
                     const std::string& log_path);

}  // namespace orbit::fw
