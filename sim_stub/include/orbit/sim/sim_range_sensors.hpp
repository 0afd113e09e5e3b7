// hal::RangeSensor implementations that ray-cast the scene from the true robot state.
//
// Both sensors measure on a fixed schedule: a new reading exists once per period, on the grid
// t = k * period of simulated time; read() between two grid points returns stale with the
// previous reading. A new reading is ray-cast from the state at the time of the read() that
// collects it and carries that time as its stamp.
// Each ray: valid with the hit distance (+ optional Gaussian noise) if something is hit within
// [min_range, max_range]; otherwise valid = false, range = 0.
//
// Fault injection (set_fault):
//  - RangeFault::stale: read() always returns stale with the last reading and its old stamp
//    (a hung driver); status().missed_replies counts these reads.
//  - RangeFault::nan: readings keep coming on schedule, but every ray has range NaN and
//    valid = true (a driver passing garbage through: the consumer must check).
//  - RangeFault::no_return: readings keep coming, every ray invalid (sensor blinded).
#pragma once

#include <cstdint>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/hal/range_sensor.hpp"
#include "orbit/sim/ray_cast.hpp"
#include "orbit/sim/rng.hpp"
#include "orbit/sim/simulator.hpp"

namespace orbit::sim {

enum class RangeFault { none, stale, nan, no_return };

// Unit direction, in the sensor frame, of a ray at (azimuth about z, then elevation towards z).
Eigen::Vector3d ray_direction(double azimuth, double elevation) noexcept;

// Ray-casts every ray of `reading` (count, azimuth, elevation, min_range, max_range set) from the
// sensor pose T_w_s and fills range / valid. noise_std > 0 adds rng's Gaussian noise per ray.
void measure_ranges(const Scene& scene, const Eigen::Isometry3d& T_w_s, double noise_std, Rng& rng,
                    hal::RangeReading& reading) noexcept;

// The schedule and fault handling common to both sensors.
class SimRangeSensor : public hal::RangeSensor {
 public:
  hal::IoResult read(hal::RangeReading& out) noexcept final;
  hal::DeviceStatus status() const noexcept final { return status_; }

  void set_fault(RangeFault fault) noexcept { fault_ = fault; }
  RangeFault fault() const noexcept { return fault_; }

  // Where the sensor is now, from the true state.
  virtual Eigen::Isometry3d sensor_in_world() noexcept = 0;

 protected:
  SimRangeSensor(Simulator& sim, std::int64_t period_ns, double noise_std, std::uint64_t stream);
  Simulator& sim_;
  hal::RangeReading reading_{};  // ray layout and range limits: set by the derived class

 private:
  std::int64_t period_ns_;
  double noise_std_;
  Rng rng_;
  hal::DeviceStatus status_{};
  RangeFault fault_ = RangeFault::none;
  bool has_reading_ = false;
  std::int64_t last_slot_ = 0;
};

// The base laser scanner (URG-04LX) at model.base_to_laser: config.scanner.count rays evenly over
// config.scanner.fov in the laser's x-y plane, ray 0 at -fov/2 (to the right), counter-clockwise.
class SimBaseScanner final : public SimRangeSensor {
 public:
  explicit SimBaseScanner(Simulator& sim);  // throws std::invalid_argument on a bad config
  Eigen::Isometry3d sensor_in_world() noexcept override;
};

// The wrist RGB-D sensor as a depth probe (config.wrist): ray 0 along the optical axis (camera
// x), then the fan. The camera pose is control::arm_forward_kinematics(model.arm, q).camera.
class SimWristDepth final : public SimRangeSensor {
 public:
  explicit SimWristDepth(Simulator& sim);  // throws std::invalid_argument on a bad config
  Eigen::Isometry3d sensor_in_world() noexcept override;

 private:
  control::ArmWorkspace ws_{};
};

}  // namespace orbit::sim
