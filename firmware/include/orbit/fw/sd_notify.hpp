// The systemd notification protocol (sd_notify(3)) without libsystemd: one datagram per message
// to the AF_UNIX socket named by $NOTIFY_SOCKET. Used by orbitd's non-RT main thread for READY=1,
// WATCHDOG=1 (only while the RT loop's heartbeat advances), STATUS= and STOPPING=1.
#pragma once

#include <cstdint>
#include <string>

namespace orbit::fw {

class SystemdNotifier {
 public:
  // Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID. Without NOTIFY_SOCKET (not started by
  // systemd) every notify() is a no-op that returns true.
  SystemdNotifier();
  ~SystemdNotifier();
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  bool active() const noexcept { return fd_ >= 0; }
  // The interval at which WATCHDOG=1 is due: half of WatchdogSec, as sd_watchdog_enabled(3)
  // advises; 0 when the unit has no watchdog (or it is meant for another process).
  std::int64_t watchdog_interval_ns() const noexcept { return watchdog_interval_ns_; }
  // Sends one message such as "READY=1" or "STATUS=...". False if the datagram was not sent.
  bool notify(const std::string& message) const noexcept;

 private:
  int fd_ = -1;
  std::string address_;  // sun_path; a leading '@' is the abstract namespace
  std::int64_t watchdog_interval_ns_ = 0;
};

}  // namespace orbit::fw
