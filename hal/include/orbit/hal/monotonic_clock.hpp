// hal::Clock on the machine's CLOCK_MONOTONIC: what orbitd's loop runs on outside of lockstep
// tests. Each release is an absolute time (TIMER_ABSTIME), so the schedule does not drift by the
// time spent between two sleeps (DESIGN §3).
#pragma once

#include <cerrno>
#include <cstdint>
#include <ctime>

#include "orbit/hal/clock.hpp"

namespace orbit::hal {

// CLOCK_MONOTONIC in ns: the time base of every real device's stamps and deadlines.
inline std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override { return monotonic_now_ns(); }

  std::int64_t sleep_until_ns(std::int64_t t_ns) noexcept override {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
    // EINTR only comes from a signal handler running on this thread; orbitd blocks its signals
    // on the RT thread, so the retries are a bound, not a path taken. Other errors (EINVAL for a
    // negative time) return at once, like a release in the past.
    constexpr int kMaxRetries = 8;
    for (int i = 0; i < kMaxRetries; ++i) {
      if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != EINTR) {
        break;
      }
    }
    return now_ns();
  }
};

}  // namespace orbit::hal
