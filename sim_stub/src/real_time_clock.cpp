#include "orbit/sim/real_time_clock.hpp"

#include <algorithm>
#include <stdexcept>

namespace orbit::sim {

RealTimeClock::RealTimeClock(Simulator& sim, std::int64_t substep_ns)
    : sim_(sim), substep_ns_(substep_ns), offset_(real_.now_ns() - sim.time_ns()) {
  if (substep_ns_ <= 0) {
    throw std::invalid_argument("orbit::sim::RealTimeClock: substep_ns must be > 0");
  }
}

std::int64_t RealTimeClock::sleep_until_ns(std::int64_t t_ns) noexcept {
  const std::int64_t woke = real_.sleep_until_ns(t_ns + offset_) - offset_;
  for (int i = 0; i < kMaxCatchUpSteps && sim_.time_ns() < woke; ++i) {
    sim_.step(std::min(substep_ns_, woke - sim_.time_ns()));
  }
  if (sim_.time_ns() < woke) {
    sim_.step(woke - sim_.time_ns());
  }
  return woke;
}

}  // namespace orbit::sim
