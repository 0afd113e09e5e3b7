// A range sensor: a set of rays from one sensor frame, each with its measured range.
// The wrist RGB-D sensor (optical axis + a fan around it) and the base laser scanner
// (a planar 240 degree scan) both report through this interface.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "orbit/hal/status.hpp"

namespace orbit::hal {

inline constexpr int kMaxRangeRays = 768;  // URG-04LX: 683 steps over 240 degrees

struct RangeRay {
  // Direction in the sensor frame (x forward): azimuth about z, then elevation towards z.
  double azimuth = 0.0;    // rad
  double elevation = 0.0;  // rad
  double range = 0.0;      // m, meaningful only when valid
  bool valid = false;      // false: no return, out of range, or a measurement error
};

struct RangeReading {
  std::int64_t stamp_ns = 0;  // CLOCK_MONOTONIC time of the measurement
  double min_range = 0.0;     // m: the sensor's specified measuring range
  double max_range = 0.0;     // m
  int count = 0;              // rays used, 0..kMaxRangeRays
  std::array<RangeRay, kMaxRangeRays> rays{};
};

// A reading a consumer may use: a sane layout and no number that is not a number (a driver
// passing NaN through). Rays without a return or out of range are normal (valid = false); a NaN
// poisons the whole reading, since its neighbours cannot be trusted either.
inline bool well_formed(const RangeReading& r) noexcept {
  if (r.count < 0 || r.count > kMaxRangeRays || !std::isfinite(r.min_range) ||
      !std::isfinite(r.max_range)) {
    return false;
  }
  for (int i = 0; i < r.count; ++i) {
    const RangeRay& ray = r.rays[static_cast<std::size_t>(i)];
    if (!std::isfinite(ray.azimuth) || !std::isfinite(ray.elevation) ||
        (ray.valid && !std::isfinite(ray.range))) {
      return false;
    }
  }
  return true;
}

class RangeSensor {
 public:
  virtual ~RangeSensor() = default;
  // Copies the newest reading into out. Returns stale when nothing new arrived since the
  // previous call (out then holds the previous reading with its original stamp).
  virtual IoResult read(RangeReading& out) noexcept = 0;
  virtual DeviceStatus status() const noexcept = 0;
};

}  // namespace orbit::hal
