// The wrist depth sensor as the controller sees it: one object measurement per depth frame, the
// surface point near the optical axis in the sensor frame {e} with the statistics behind its
// confidence (control::measure_surface_point). Where it comes from is the implementation's
// business: orbit-depthd over a Unix datagram socket (hal/depth/), or the simulator's ray fan
// measured in-process (firmware/ray_fan_object_point.hpp). The temporal filter (hysteresis,
// re-centre, "object lost") runs in the cycle, on the pose of {e} at the frame's stamp.
#pragma once

#include <cstdint>

#include "orbit/control/object_estimator.hpp"
#include "orbit/hal/status.hpp"

namespace orbit::hal {

struct ObjectPointReading {
  std::int64_t stamp_ns = 0;   // CLOCK_MONOTONIC time of the depth frame
  std::uint32_t sequence = 0;  // frame counter of the source (gaps = frames lost on the way)
  control::DepthMeasurement measurement{};
};

class ObjectPointSensor {
 public:
  virtual ~ObjectPointSensor() = default;
  // Copies the newest measurement into out; never blocks. Returns stale when nothing new arrived
  // since the previous call, the first one included (out then keeps the previous reading), and
  // comm_error when the transport itself failed (the socket is gone).
  virtual IoResult read(ObjectPointReading& out) noexcept = 0;
  virtual DeviceStatus status() const noexcept = 0;
};

}  // namespace orbit::hal
