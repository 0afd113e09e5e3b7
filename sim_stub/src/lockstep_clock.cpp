#include "orbit/sim/lockstep_clock.hpp"

#include <algorithm>
#include <stdexcept>

namespace orbit::sim {

LockstepClock::LockstepClock(Simulator& sim, std::int64_t substep_ns)
    : sim_(sim), substep_ns_(substep_ns) {
  if (substep_ns_ <= 0) {
    throw std::invalid_argument("orbit::sim::LockstepClock: substep_ns must be > 0");
  }
}

std::int64_t LockstepClock::sleep_until_ns(std::int64_t t_ns) noexcept {
  while (sim_.time_ns() < t_ns) {
    sim_.step(std::min(substep_ns_, t_ns - sim_.time_ns()));
  }
  return sim_.time_ns();
}

}  // namespace orbit::sim
