// The drives' communication watchdog, shared by SimArm and SimBase (SimConfig::
// drive_command_timeout_ns). Polled from the device's read/write calls, so a timeout is noticed
// at the first call after it expired: within one control period in a lockstep loop, during which
// the robot keeps its last command (the real drive would stop exactly at the timeout).
#pragma once

#include <cstdint>

namespace orbit::sim {

class DriveWatchdog {
 public:
  explicit DriveWatchdog(std::int64_t timeout_ns) noexcept : timeout_ns_(timeout_ns) {}
  // A setpoint arrived (or the device was enabled / reset) at now_ns.
  void kick(std::int64_t now_ns) noexcept { last_ns_ = now_ns; }
  bool expired(std::int64_t now_ns) const noexcept {
    return timeout_ns_ > 0 && now_ns - last_ns_ > timeout_ns_;
  }

 private:
  std::int64_t timeout_ns_;
  std::int64_t last_ns_ = 0;
};

}  // namespace orbit::sim
