// hal::Clock for tests: simulated time. sleep_until_ns does not wait; it steps the simulator in
// fixed substeps up to the requested time, so a 60 s scenario runs in well under a second and
// every run is the same (DESIGN §3).
#pragma once

#include <cstdint>

#include "orbit/hal/clock.hpp"
#include "orbit/sim/simulator.hpp"

namespace orbit::sim {

class LockstepClock final : public hal::Clock {
 public:
  // substep_ns > 0 (throws std::invalid_argument otherwise): the integration step. The last
  // substep before a wake-up is shortened so time lands exactly on t_ns.
  explicit LockstepClock(Simulator& sim, std::int64_t substep_ns = 1'000'000);

  std::int64_t now_ns() const noexcept override { return sim_.time_ns(); }
  // A time in the past or present returns at once (like clock_nanosleep with TIMER_ABSTIME).
  // Bound: ceil((t_ns - now) / substep_ns) steps.
  std::int64_t sleep_until_ns(std::int64_t t_ns) noexcept override;

  std::int64_t substep_ns() const noexcept { return substep_ns_; }

 private:
  Simulator& sim_;
  std::int64_t substep_ns_;
};

}  // namespace orbit::sim
