// Parameters of the simulated robot's dynamics and sensors. Defaults come from the youBot facts
// sheet (/work/shared/reference/youbot-facts.md); a test sets what it needs explicitly.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <numbers>

#include "orbit/control/types.hpp"

namespace orbit::sim {

inline constexpr double kSimInf = std::numeric_limits<double>::infinity();

// Encoder resolution at the joint: one tick of a 4000-count motor encoder through the gearbox.
constexpr double encoder_resolution(double gear_reduction) noexcept {
  return 2.0 * std::numbers::pi / (4000.0 * gear_reduction);
}

// The planar URG-04LX on the base (model.base_to_laser): `count` rays evenly over `fov`,
// centred on the laser's x axis; a new scan every `period_ns`.
struct ScannerConfig {
  int count = 683;                                // URG-04LX steps (<= hal::kMaxRangeRays)
  double fov = 240.0 * std::numbers::pi / 180.0;  // rad, first to last ray
  double min_range = 0.02;                        // m
  double max_range = 5.6;                         // m
  std::int64_t period_ns = 100'000'000;           // 10 Hz
  double range_noise_std = 0.0;                   // m, Gaussian, per ray
};

// The wrist RGB-D sensor as a depth probe: ray 0 on the optical axis (camera x), then a
// grid x grid fan over +-half_angle in azimuth and elevation (its centre cell, which would
// duplicate ray 0 for odd grid, is left out).
struct WristDepthConfig {
  int grid = 5;
  double half_angle = 5.0 * std::numbers::pi / 180.0;  // rad
  double min_range = 0.1;                              // m
  double max_range = 4.0;                              // m
  std::int64_t period_ns = 33'333'333;                 // 30 Hz
  double range_noise_std = 0.0;                        // m, Gaussian, per ray
};

struct SimConfig {
  // Arm joints: commanded velocity -> first-order lag -> |v| <= model max_velocity ->
  // |dv/dt| <= max_acceleration -> position -> position limits.
  double arm_lag_tau = 0.020;  // s; 0 = no lag (the velocity follows the command at once)
  // AP11 of YA arm-N.cfg (2000 motor rpm/s at the joint). kSimInf disables the limit.
  std::array<double, control::kArmJoints> arm_max_acceleration{1.343, 1.343, 2.094, 2.950, 2.950};

  // Wheels: the same chain; velocity limit AP4, acceleration AP11 at the wheel (YA base*.cfg).
  double wheel_lag_tau = 0.020;           // s
  double wheel_max_velocity = 16.21;      // rad/s
  double wheel_max_acceleration = 8.106;  // rad/s^2

  // Encoder quantization of the reported angles (feedback only; the true state is continuous).
  bool quantize_encoders = false;
  std::array<double, control::kArmJoints> arm_encoder_resolution{
      encoder_resolution(156.0), encoder_resolution(156.0), encoder_resolution(100.0),
      encoder_resolution(71.0), encoder_resolution(71.0)};
  double wheel_encoder_resolution = encoder_resolution(25.84);

  // Gaussian measurement noise (feedback only), white, from per-device streams of `seed`.
  double arm_position_noise_std = 0.0;       // rad
  double odometry_position_noise_std = 0.0;  // m, on x and y
  double odometry_heading_noise_std = 0.0;   // rad
  std::uint64_t seed = 1;

  // The drives' communication watchdog (TMCL GP 90; YA's arm and base configs set 0.1 s): a
  // device that receives no accepted setpoint for longer than this while enabled latches
  // hal::kFaultCommTimeout and stops. 0 = off (the default, so a test opts in).
  std::int64_t drive_command_timeout_ns = 0;

  ScannerConfig scanner{};
  WristDepthConfig wrist{};

  // Initial state and time.
  control::ArmVector initial_q = control::ArmVector::Zero();  // clamped into the limits
  control::BasePose initial_pose{};
  std::int64_t start_time_ns = 0;
};

}  // namespace orbit::sim
