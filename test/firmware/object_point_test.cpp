// PoseHistory (a depth frame placed with the camera pose of its own stamp) and RayFanObjectPoint
// (the simulator's wrist fan measured in-process, as orbit-depthd measures a depth image).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "orbit/fw/pose_history.hpp"
#include "orbit/fw/ray_fan_object_point.hpp"

namespace orbit::fw {
namespace {

Eigen::Isometry3d at_x(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x;
  return T;
}

TEST(PoseHistory, NewestAtOrBeforeTheStampOldestBeyondEmptyIsNone) {
  PoseHistory h;
  Eigen::Isometry3d T;
  EXPECT_FALSE(h.at(0, T));
  for (int k = 0; k < 100; ++k) {
    h.push(k * 4, at_x(k));  // t = 4k ns, pose x = k
  }
  ASSERT_TRUE(h.at(99 * 4, T));
  EXPECT_EQ(T.translation().x(), 99.0);
  ASSERT_TRUE(h.at(50 * 4 + 3, T));
  EXPECT_EQ(T.translation().x(), 50.0);
  ASSERT_TRUE(h.at(1'000'000, T));  // newer than all: the newest
  EXPECT_EQ(T.translation().x(), 99.0);
  // 64 held: entries 36..99; older stamps get the oldest held.
  ASSERT_TRUE(h.at(10 * 4, T));
  EXPECT_EQ(T.translation().x(), 100.0 - PoseHistory::kCapacity);
  h.clear();
  EXPECT_FALSE(h.at(0, T));
}

// A fan whose every ray hits a plane x = depth of the sensor frame.
class PlaneFan final : public hal::RangeSensor {
 public:
  hal::IoResult read(hal::RangeReading& out) noexcept override {
    if (!fresh) {
      return hal::IoResult::stale;
    }
    fresh = false;
    out = reading;
    return hal::IoResult::ok;
  }
  hal::DeviceStatus status() const noexcept override { return {}; }

  explicit PlaneFan(double depth) {
    reading.min_range = 0.1;
    reading.max_range = 4.0;
    int n = 0;
    for (int i = -3; i <= 3; ++i) {
      for (int j = -3; j <= 3; ++j) {
        hal::RangeRay& r = reading.rays[static_cast<std::size_t>(n++)];
        r.azimuth = 0.02 * i;
        r.elevation = 0.02 * j;
        r.range = depth / (std::cos(r.elevation) * std::cos(r.azimuth));
        r.valid = true;
      }
    }
    reading.count = n;
    reading.stamp_ns = 123;
  }
  hal::RangeReading reading;
  bool fresh = true;
};

TEST(RayFanObjectPoint, MeasuresThePlanePointOnTheAxisStaleWhenNothingNew) {
  PlaneFan fan(0.7);
  const control::ObjectEstimatorConfig config;
  RayFanObjectPoint sensor(fan, config);
  hal::ObjectPointReading out;
  ASSERT_EQ(sensor.read(out), hal::IoResult::ok);
  EXPECT_TRUE(out.measurement.confident);
  EXPECT_LT((out.measurement.p_e - Eigen::Vector3d(0.7, 0.0, 0.0)).norm(), 1e-9);
  EXPECT_EQ(out.measurement.inliers, 49);
  EXPECT_EQ(out.stamp_ns, 123);
  EXPECT_EQ(out.sequence, 1u);
  EXPECT_EQ(sensor.read(out), hal::IoResult::stale);
}

TEST(RayFanObjectPoint, ReadingWithANanRayIsRejectedAndCounted) {
  PlaneFan fan(0.7);
  fan.reading.rays[5].range = std::numeric_limits<double>::quiet_NaN();
  const control::ObjectEstimatorConfig config;
  RayFanObjectPoint sensor(fan, config);
  hal::ObjectPointReading out;
  EXPECT_EQ(sensor.read(out), hal::IoResult::rejected);
  EXPECT_EQ(sensor.rejected_readings(), 1u);
  EXPECT_EQ(sensor.status().total_missed_replies, 1u);
  // Out-of-range returns are holes, not errors: 48 of 49 rays still see the plane.
  fan.reading.rays[5].range = 9.0;
  fan.fresh = true;
  ASSERT_EQ(sensor.read(out), hal::IoResult::ok);
  EXPECT_EQ(out.measurement.valid_rays, 48);
  EXPECT_TRUE(out.measurement.confident);
}

}  // namespace
}  // namespace orbit::fw
