// When orbitd may tell systemd it is alive (WATCHDOG=1): only if the RT loop's heartbeat moved
// since the last ping and the loop is not overrunning. A stuck or starved RT thread then stops
// the pings while the healthy main thread runs on, and systemd restarts the service.
#pragma once

#include <cstdint>

namespace orbit::fw {

class WatchdogGate {
 public:
  explicit WatchdogGate(int overrun_fault_count) noexcept : max_streak_(overrun_fault_count) {}

  // Called once per watchdog interval with the loop's heartbeat and current overrun streak.
  bool should_ping(std::int64_t heartbeat, int overrun_streak) noexcept {
    const bool alive = heartbeat != last_heartbeat_ && overrun_streak < max_streak_;
    last_heartbeat_ = heartbeat;
    return alive;
  }

 private:
  int max_streak_;
  std::int64_t last_heartbeat_ = -1;
};

}  // namespace orbit::fw
