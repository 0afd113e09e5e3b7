// Synthetic base-laser scans for the scan-memory tests: the URG-04LX layout of the simulator
// (683 rays over 240 degrees, ray 0 to the right) ray-cast against a sim::Scene from a given
// base pose, on the robot model of config/youbot.urdf.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "orbit/control/footprint_distance.hpp"
#include "orbit/control/robot_model.hpp"
#include "orbit/fw/robot_description.hpp"
#include "orbit/hal/range_sensor.hpp"
#include "orbit/sim/ray_cast.hpp"
#include "orbit/sim/rng.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/sim_range_sensors.hpp"

namespace orbit::fw::test {

inline constexpr int kRays = 683;
inline constexpr double kFov = 240.0 * std::numbers::pi / 180.0;
inline constexpr double kStep = kFov / (kRays - 1);  // rad between rays
inline constexpr std::int64_t kScanPeriodNs = 100'000'000;

inline const control::RobotModel& model() {
  static const control::RobotModel m =
      load_robot_model(std::string(ORBIT_SOURCE_DIR) + "/config/youbot.urdf");
  return m;
}

inline double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

// The layout without ranges (every ray invalid).
inline hal::RangeReading empty_scan(std::int64_t stamp_ns) {
  hal::RangeReading s;
  s.stamp_ns = stamp_ns;
  s.min_range = 0.02;
  s.max_range = 5.6;
  s.count = kRays;
  for (int i = 0; i < kRays; ++i) {
    s.rays[static_cast<std::size_t>(i)].azimuth = -0.5 * kFov + i * kStep;
  }
  return s;
}

inline Eigen::Isometry3d laser_in_world(const control::BasePose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.x, pose.y, model().base_link_height);
  return T * model().base_to_laser;
}

inline hal::RangeReading scan_scene(const sim::Scene& scene, const control::BasePose& pose,
                                    std::int64_t stamp_ns) {
  hal::RangeReading s = empty_scan(stamp_ns);
  sim::Rng rng(1);
  sim::measure_ranges(scene, laser_in_world(pose), 0.0, rng, s);
  return s;
}

// The end point of ray i in the world (x, y), for a valid ray.
inline Eigen::Vector2d hit_point(const hal::RangeReading& s, int i, const control::BasePose& pose) {
  const hal::RangeRay& r = s.rays[static_cast<std::size_t>(i)];
  const Eigen::Vector3d p =
      laser_in_world(pose) * (r.range * sim::ray_direction(r.azimuth, r.elevation));
  return {p.x(), p.y()};
}

// Exact footprint distance of a vertical cylinder (the disc's distance from the rectangle).
inline double true_distance(const control::BasePose& pose, const Eigen::Vector2d& centre,
                            double radius) {
  const Eigen::Vector2d p_b =
      Eigen::Rotation2Dd(-pose.theta) * (centre - Eigen::Vector2d(pose.x, pose.y));
  return control::rectangle_signed_distance(0.5 * model().footprint.length,
                                            0.5 * model().footprint.width, p_b)
             .distance -
         radius;
}

}  // namespace orbit::fw::test
