// The real range sensors stamp their readings with CLOCK_MONOTONIC: the scanner's thread and
// orbit-depthd (another process) have no other clock. The cycle judges staleness and places depth
// frames on its own injected clock, whose time base may differ: the real-time simulator's clock
// is CLOCK_MONOTONIC minus a fixed offset. These wrappers put a fresh reading's stamp on the
// cycle clock's base (the offset is taken at each read, two clock reads, so any clock works).
// Without them a real sensor's stamps would lie hours in the cycle's future: never stale.
#pragma once

#include <cstdint>

#include "orbit/hal/clock.hpp"
#include "orbit/hal/monotonic_clock.hpp"
#include "orbit/hal/object_point_sensor.hpp"
#include "orbit/hal/range_sensor.hpp"

namespace orbit::fw {

class MonotonicStampTranslator {
 public:
  explicit MonotonicStampTranslator(const hal::Clock& cycle_clock) noexcept : clock_(cycle_clock) {}
  std::int64_t to_cycle_clock(std::int64_t monotonic_ns) const noexcept {
    return monotonic_ns - (monotonic_.now_ns() - clock_.now_ns());
  }

 private:
  const hal::Clock& clock_;
  hal::MonotonicClock monotonic_;
};

// Sensor: hal::RangeSensor or hal::ObjectPointSensor; Reading: its reading type. Only an ok
// reading is fresh, and only its stamp is used (a stale one keeps whatever the inner sensor left
// in out, which the cycle ignores).
template <class Sensor, class Reading>
class OnCycleClock final : public Sensor {
 public:
  OnCycleClock(Sensor& inner, const hal::Clock& cycle_clock) noexcept
      : inner_(inner), stamps_(cycle_clock) {}
  hal::IoResult read(Reading& out) noexcept override {
    const hal::IoResult r = inner_.read(out);
    if (r == hal::IoResult::ok) {
      out.stamp_ns = stamps_.to_cycle_clock(out.stamp_ns);
    }
    return r;
  }
  hal::DeviceStatus status() const noexcept override { return inner_.status(); }

 private:
  Sensor& inner_;
  MonotonicStampTranslator stamps_;
};

using RangeSensorOnCycleClock = OnCycleClock<hal::RangeSensor, hal::RangeReading>;
using ObjectPointSensorOnCycleClock = OnCycleClock<hal::ObjectPointSensor, hal::ObjectPointReading>;

}  // namespace orbit::fw
