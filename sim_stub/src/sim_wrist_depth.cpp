#include <cmath>
#include <stdexcept>

#include "orbit/sim/sim_range_sensors.hpp"

namespace orbit::sim {

namespace {
constexpr std::uint64_t kWristStream = 3;

int fan_size(int grid) {
  return 1 + grid * grid - (grid % 2);
}

const WristDepthConfig& checked(const WristDepthConfig& c) {
  const bool ok = c.grid >= 0 && c.grid <= 27 && fan_size(c.grid) <= hal::kMaxRangeRays &&
                  std::isfinite(c.half_angle) && c.half_angle >= 0.0 &&
                  std::isfinite(c.min_range) && std::isfinite(c.max_range) && c.min_range >= 0.0 &&
                  c.min_range < c.max_range && c.period_ns > 0 &&
                  std::isfinite(c.range_noise_std) && c.range_noise_std >= 0.0;
  if (!ok) {
    throw std::invalid_argument(
        "orbit::sim::SimWristDepth: wrist config: need 0 <= grid with 1 + grid^2 rays <= "
        "kMaxRangeRays, half_angle >= 0, 0 <= min_range < max_range, period_ns > 0, "
        "range_noise_std >= 0");
  }
  return c;
}
}  // namespace

SimWristDepth::SimWristDepth(Simulator& sim)
    : SimRangeSensor(sim, checked(sim.config().wrist).period_ns, sim.config().wrist.range_noise_std,
                     kWristStream) {
  const WristDepthConfig& c = sim.config().wrist;
  reading_.min_range = c.min_range;
  reading_.max_range = c.max_range;
  int n = 0;
  reading_.rays[0].azimuth = 0.0;  // the optical axis
  reading_.rays[0].elevation = 0.0;
  ++n;
  const int g = c.grid;
  for (int i = 0; i < g; ++i) {
    for (int k = 0; k < g; ++k) {
      if (g % 2 == 1 && i == g / 2 && k == g / 2) {
        continue;  // that is ray 0
      }
      hal::RangeRay& r = reading_.rays[static_cast<std::size_t>(n++)];
      const double step = g > 1 ? 2.0 * c.half_angle / (g - 1) : 0.0;
      r.azimuth = -c.half_angle + step * k;
      r.elevation = -c.half_angle + step * i;
    }
  }
  reading_.count = n;
}

Eigen::Isometry3d SimWristDepth::sensor_in_world() noexcept {
  control::arm_forward_kinematics(sim_.model().arm, sim_.q(), ws_);
  return sim_.base_in_world() * ws_.camera;
}

}  // namespace orbit::sim
