// The time source of the control loop, injected so tests run in lockstep (DESIGN §3).
#pragma once

#include <cstdint>

namespace orbit::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time, ns.
  virtual std::int64_t now_ns() const noexcept = 0;
  // Blocks until the absolute monotonic time t_ns (a real clock) or advances to it (lockstep).
  // Returns the time it woke: read right after the wait, so the caller's wake-up latency does not
  // include whatever the clock does after waking (the real-time simulator steps its world then).
  virtual std::int64_t sleep_until_ns(std::int64_t t_ns) noexcept = 0;
};

}  // namespace orbit::hal
