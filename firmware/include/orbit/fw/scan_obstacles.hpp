// Obstacle points for the controller from a planar laser scan: each valid ray becomes a point in
// the world (through the laser's mount and the base pose at the scan), and the scan is thinned
// to one point per angular sector, the one nearest the base footprint, so that every direction
// keeps its nearest obstacle and the controller's row count stays bounded.
#pragma once

#include "orbit/control/whole_body_controller.hpp"
#include "orbit/hal/range_sensor.hpp"

namespace orbit::fw {

struct ScanObstacles {
  std::array<control::CircleObstacle, control::kMaxObstacles> points{};
  int count = 0;
  std::int64_t stamp_ns = 0;
};

// Rays with NaN/Inf range or outside [min_range, max_range] are skipped (they are no obstacle).
void scan_to_obstacles(const hal::RangeReading& scan, const control::RobotModel& model,
                       const control::BasePose& base_at_scan, ScanObstacles& out) noexcept;

}  // namespace orbit::fw
