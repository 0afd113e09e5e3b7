#include "orbit/fw/ray_fan_object_point.hpp"

#include <cmath>
#include <span>

namespace orbit::fw {

hal::IoResult RayFanObjectPoint::read(hal::ObjectPointReading& out) noexcept {
  const hal::IoResult r = fan_.read(reading_);
  if (r != hal::IoResult::ok) {
    return r;
  }
  if (!hal::well_formed(reading_)) {
    ++rejected_;
    return hal::IoResult::rejected;
  }
  const int n = std::min(reading_.count, control::kMaxDepthRays);
  for (int i = 0; i < n; ++i) {
    const hal::RangeRay& ray = reading_.rays[static_cast<std::size_t>(i)];
    control::DepthRay& d = rays_[static_cast<std::size_t>(i)];
    // (azimuth about z, then elevation towards z), as hal::RangeRay defines it.
    const double ce = std::cos(ray.elevation);
    d.d_e = {ce * std::cos(ray.azimuth), ce * std::sin(ray.azimuth), std::sin(ray.elevation)};
    d.range = ray.range;
    // The sensor's own measuring range bounds what counts as a return, as for a camera.
    d.valid = ray.valid && ray.range >= reading_.min_range && ray.range <= reading_.max_range;
  }
  out.stamp_ns = reading_.stamp_ns;
  out.sequence = ++sequence_;
  out.measurement = control::measure_surface_point(
      config_, std::span<const control::DepthRay>(rays_.data(), static_cast<std::size_t>(n)), ws_);
  return hal::IoResult::ok;
}

hal::DeviceStatus RayFanObjectPoint::status() const noexcept {
  hal::DeviceStatus s = fan_.status();
  s.total_missed_replies += rejected_;
  return s;
}

}  // namespace orbit::fw
