// A range sensor: a set of rays from one sensor frame, each with its measured range.
// The wrist RGB-D sensor (optical axis + a fan around it) and the base laser scanner
// (a planar 240 degree scan) both report through this interface.
#pragma once

#include <array>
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

class RangeSensor {
 public:
  virtual ~RangeSensor() = default;
  // Copies the newest reading into out. Returns stale when nothing new arrived since the
  // previous call (out then holds the previous reading with its original stamp).
  virtual IoResult read(RangeReading& out) noexcept = 0;
  virtual DeviceStatus status() const noexcept = 0;
};

}  // namespace orbit::hal
