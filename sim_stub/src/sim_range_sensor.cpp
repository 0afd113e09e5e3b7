#include <cmath>
#include <limits>

#include "orbit/sim/sim_range_sensors.hpp"

namespace orbit::sim {

Eigen::Vector3d ray_direction(double azimuth, double elevation) noexcept {
  const double ce = std::cos(elevation);
  return Eigen::Vector3d(ce * std::cos(azimuth), ce * std::sin(azimuth), std::sin(elevation));
}

void measure_ranges(const Scene& scene, const Eigen::Isometry3d& T_w_s, double noise_std, Rng& rng,
                    hal::RangeReading& reading) noexcept {
  Ray ray;
  ray.origin = T_w_s.translation();
  for (int i = 0; i < reading.count; ++i) {
    hal::RangeRay& r = reading.rays[static_cast<std::size_t>(i)];
    ray.direction = T_w_s.linear() * ray_direction(r.azimuth, r.elevation);
    const RayHit hit = cast_ray(scene, ray, reading.max_range);
    r.valid = hit.kind != HitKind::none && hit.distance >= reading.min_range;
    r.range = r.valid ? hit.distance : 0.0;
    if (r.valid && noise_std > 0.0) {
      r.range += noise_std * rng.gaussian();
    }
  }
}

SimRangeSensor::SimRangeSensor(Simulator& sim, std::int64_t period_ns, double noise_std,
                               std::uint64_t stream)
    : sim_(sim),
      period_ns_(period_ns),
      noise_std_(noise_std),
      rng_(device_seed(sim.config().seed, stream)) {
  status_.enabled = true;
}

hal::IoResult SimRangeSensor::read(hal::RangeReading& out) noexcept {
  if (fault_ == RangeFault::stale) {
    ++status_.missed_replies;
    ++status_.total_missed_replies;
    out = reading_;
    return hal::IoResult::stale;
  }
  status_.missed_replies = 0;
  const std::int64_t now = sim_.time_ns();
  // Floor division: the grid slot of now, also for negative times.
  std::int64_t slot = now / period_ns_;
  if (now % period_ns_ != 0 && now < 0) {
    --slot;
  }
  if (has_reading_ && slot <= last_slot_) {
    out = reading_;
    return hal::IoResult::stale;
  }
  has_reading_ = true;
  last_slot_ = slot;
  reading_.stamp_ns = now;
  measure_ranges(sim_.scene(), sensor_in_world(), noise_std_, rng_, reading_);
  if (fault_ == RangeFault::nan || fault_ == RangeFault::no_return) {
    for (int i = 0; i < reading_.count; ++i) {
      hal::RangeRay& r = reading_.rays[static_cast<std::size_t>(i)];
      r.valid = fault_ == RangeFault::nan;
      r.range = r.valid ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    }
  }
  out = reading_;
  return hal::IoResult::ok;
}

}  // namespace orbit::sim
