// The mecanum base as the controller sees it: wheel feedback, odometry, a twist setpoint.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/hal/status.hpp"

namespace orbit::hal {

inline constexpr int kWheelCount = 4;  // LF, RF, LB, RB

struct BaseFeedback {
  std::int64_t stamp_ns = 0;
  std::array<double, kWheelCount> wheel_angle{};     // rad
  std::array<double, kWheelCount> wheel_velocity{};  // rad/s
  // Odometry: pose of base_link in the odometry frame (integrated wheel motion).
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad
  // Measured twist of base_link in its own frame.
  double vx = 0.0, vy = 0.0, wz = 0.0;  // m/s, m/s, rad/s
  bool fresh = false;
};

class Base {
 public:
  virtual ~Base() = default;
  virtual IoResult enable(bool on) noexcept = 0;
  virtual IoResult read(BaseFeedback& out) noexcept = 0;
  // Twist setpoint of base_link in its own frame (x forward, y left, wz counter-clockwise).
  virtual IoResult write_twist(double vx, double vy, double wz) noexcept = 0;
  virtual DeviceStatus status() const noexcept = 0;
  virtual IoResult reset_faults() noexcept = 0;
};

}  // namespace orbit::hal
