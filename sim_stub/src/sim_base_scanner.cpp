#include <cmath>
#include <stdexcept>

#include "orbit/sim/sim_range_sensors.hpp"

namespace orbit::sim {

namespace {
constexpr std::uint64_t kScannerStream = 2;

const ScannerConfig& checked(const ScannerConfig& c) {
  const bool ok = c.count >= 1 && c.count <= hal::kMaxRangeRays && std::isfinite(c.fov) &&
                  c.fov >= 0.0 && std::isfinite(c.min_range) && std::isfinite(c.max_range) &&
                  c.min_range >= 0.0 && c.min_range < c.max_range && c.period_ns > 0 &&
                  std::isfinite(c.range_noise_std) && c.range_noise_std >= 0.0;
  if (!ok) {
    throw std::invalid_argument(
        "orbit::sim::SimBaseScanner: scanner config: need 1 <= count <= kMaxRangeRays, "
        "fov >= 0, 0 <= min_range < max_range, period_ns > 0, range_noise_std >= 0");
  }
  return c;
}
}  // namespace

SimBaseScanner::SimBaseScanner(Simulator& sim)
    : SimRangeSensor(sim, checked(sim.config().scanner).period_ns,
                     sim.config().scanner.range_noise_std, kScannerStream) {
  const ScannerConfig& c = sim.config().scanner;
  reading_.min_range = c.min_range;
  reading_.max_range = c.max_range;
  reading_.count = c.count;
  const double step = c.count > 1 ? c.fov / (c.count - 1) : 0.0;
  for (int i = 0; i < c.count; ++i) {
    hal::RangeRay& r = reading_.rays[static_cast<std::size_t>(i)];
    r.azimuth = c.count > 1 ? -0.5 * c.fov + step * i : 0.0;
    r.elevation = 0.0;
  }
}

Eigen::Isometry3d SimBaseScanner::sensor_in_world() noexcept {
  return sim_.base_in_world() * sim_.model().base_to_laser;
}

}  // namespace orbit::sim
