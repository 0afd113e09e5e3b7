// The arm as the controller sees it: five joint angles and velocities, velocity setpoints.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/hal/status.hpp"

namespace orbit::hal {

inline constexpr int kArmJointCount = 5;

struct ArmFeedback {
  std::int64_t stamp_ns = 0;                      // CLOCK_MONOTONIC time the feedback was sampled
  std::array<double, kArmJointCount> position{};  // rad, URDF convention
  std::array<double, kArmJointCount> velocity{};  // rad/s
  std::array<double, kArmJointCount> effort{};    // N m (from motor current); 0 if unknown
  bool fresh = false;                             // false: repeated from an earlier cycle
};

class Arm {
 public:
  virtual ~Arm() = default;
  // Powers the drives (true) or commands zero velocity and releases them (false).
  virtual IoResult enable(bool on) noexcept = 0;
  // Latest joint feedback; never blocks beyond the cycle's I/O deadline.
  virtual IoResult read(ArmFeedback& out) noexcept = 0;
  // Joint velocity setpoints, rad/s. NaN or Inf entries are rejected and nothing is sent.
  virtual IoResult write_velocity(const std::array<double, kArmJointCount>& qd) noexcept = 0;
  virtual DeviceStatus status() const noexcept = 0;
  // Clears latched drive faults; only ever called on an explicit operator reset.
  virtual IoResult reset_faults() noexcept = 0;
};

}  // namespace orbit::hal
