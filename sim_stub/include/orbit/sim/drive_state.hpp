// The drive-side state SimArm and SimBase share: enable, latched fault flags, injected feedback
// drop-outs and the communication watchdog (SimConfig::drive_command_timeout_ns). The watchdog is
// polled from the device's read/write calls, so a timeout is noticed at the first call after it
// expired: within one control period in a lockstep loop, during which the robot keeps its last
// command (the real drive would stop exactly at the timeout).
#pragma once

#include <cstdint>

#include "orbit/hal/status.hpp"

namespace orbit::sim {

class SimDriveState {
 public:
  explicit SimDriveState(std::int64_t timeout_ns) noexcept : timeout_ns_(timeout_ns) {}

  const hal::DeviceStatus& status() const noexcept { return status_; }
  bool faulted() const noexcept { return status_.faults != hal::kFaultNone; }

  void enable(bool on, std::int64_t now_ns) noexcept {
    status_.enabled = on;
    last_setpoint_ns_ = now_ns;
  }
  void add_faults(std::uint32_t flags) noexcept { status_.faults |= flags; }
  void reset_faults(std::int64_t now_ns) noexcept {
    status_.faults = hal::kFaultNone;
    last_setpoint_ns_ = now_ns;
  }
  // Latches kFaultCommTimeout when an enabled drive went without a setpoint for too long.
  // Returns faulted(): the caller then stops the motors.
  bool poll(std::int64_t now_ns) noexcept {
    if (status_.enabled && timeout_ns_ > 0 && now_ns - last_setpoint_ns_ > timeout_ns_) {
      add_faults(hal::kFaultCommTimeout);
    }
    return faulted();
  }

  void drop_feedback(int cycles) noexcept { dropout_ = cycles > 0 ? cycles : 0; }
  // One read: true when an injected drop-out swallows it (counted as a missed reply).
  bool read_dropped() noexcept {
    if (dropout_ <= 0) {
      status_.missed_replies = 0;
      return false;
    }
    --dropout_;
    ++status_.missed_replies;
    ++status_.total_missed_replies;
    return true;
  }
  // One setpoint: ok (accepted: the watchdog is fed), fault or not_enabled (not applied).
  hal::IoResult accept_setpoint(std::int64_t now_ns) noexcept {
    if (faulted()) {
      return hal::IoResult::fault;
    }
    if (!status_.enabled) {
      return hal::IoResult::not_enabled;
    }
    last_setpoint_ns_ = now_ns;
    return hal::IoResult::ok;
  }

 private:
  std::int64_t timeout_ns_;
  std::int64_t last_setpoint_ns_ = 0;
  hal::DeviceStatus status_{};
  int dropout_ = 0;
};

}  // namespace orbit::sim
