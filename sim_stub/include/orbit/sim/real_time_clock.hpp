// hal::Clock for running the simulator in real time: the loop sleeps on CLOCK_MONOTONIC like on
// the robot, and on each wake-up the simulated world is stepped up to the present. Simulated
// time is the monotonic clock minus a fixed offset, so the stamps the simulated devices give and
// the loop's clock agree. Used by orbitd's real-clock runs on --hal sim (timing runs).
#pragma once

#include <cstdint>

#include "orbit/hal/monotonic_clock.hpp"
#include "orbit/sim/simulator.hpp"

namespace orbit::sim {

class RealTimeClock final : public hal::Clock {
 public:
  // substep_ns > 0 (throws std::invalid_argument otherwise): the world's integration step.
  explicit RealTimeClock(Simulator& sim, std::int64_t substep_ns = 1'000'000);

  // Thread-safe: any thread may read the time (the operator input thread stamps commands).
  std::int64_t now_ns() const noexcept override { return real_.now_ns() - offset_; }
  // Sleeps to t_ns, then steps the world to the time it woke. Bound: after a stall longer than
  // kMaxCatchUpSteps substeps the world jumps the rest in one step (the robot would have moved
  // on its last command meanwhile too; the supervisor sees the overruns).
  std::int64_t sleep_until_ns(std::int64_t t_ns) noexcept override;

  static constexpr int kMaxCatchUpSteps = 1000;

 private:
  Simulator& sim_;
  hal::MonotonicClock real_;
  std::int64_t substep_ns_;
  std::int64_t offset_;
};

}  // namespace orbit::sim
