// The wrist depth sensor as a ray fan (the simulator's SimWristDepth: ray 0 on the optical axis,
// then a fan around it) turned into one object measurement per reading, in-process: what
// orbit-depthd does with a camera's depth image, done on the simulator's rays. The cycle then
// sees the same hal::ObjectPointSensor whichever the source.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/control/object_estimator.hpp"
#include "orbit/hal/object_point_sensor.hpp"
#include "orbit/hal/range_sensor.hpp"

namespace orbit::fw {

class RayFanObjectPoint final : public hal::ObjectPointSensor {
 public:
  // fan and config must outlive this; config must have passed validate().
  RayFanObjectPoint(hal::RangeSensor& fan, const control::ObjectEstimatorConfig& config) noexcept
      : fan_(fan), config_(config) {}

  // ok with this reading's measurement; stale when the fan has nothing new; rejected (counted in
  // status().total_missed_replies) for a reading a driver corrupted: a bad layout or a ray that
  // claims a range that is not a number. Such a frame is no measurement at all, not one with
  // holes: its neighbours cannot be trusted either.
  hal::IoResult read(hal::ObjectPointReading& out) noexcept override;
  hal::DeviceStatus status() const noexcept override;

  std::uint64_t rejected_readings() const noexcept { return rejected_; }

 private:
  hal::RangeSensor& fan_;
  const control::ObjectEstimatorConfig& config_;
  hal::RangeReading reading_{};
  std::array<control::DepthRay, control::kMaxDepthRays> rays_{};
  control::DepthWorkspace ws_{};
  std::uint32_t sequence_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace orbit::fw
