#include "orbit/fw/scan_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "orbit/control/footprint_distance.hpp"

namespace orbit::fw {

void scan_to_obstacles(const hal::RangeReading& scan, const control::RobotModel& model,
                       const control::BasePose& base_at_scan, ScanObstacles& out) noexcept {
  constexpr int kSectors = control::kMaxObstacles;
  std::array<double, kSectors> best{};
  best.fill(std::numeric_limits<double>::infinity());
  std::array<Eigen::Vector2d, kSectors> best_p{};
  const double hx = 0.5 * model.footprint.length;
  const double hy = 0.5 * model.footprint.width;
  const Eigen::Rotation2Dd R(base_at_scan.theta);
  const Eigen::Vector2d t(base_at_scan.x, base_at_scan.y);
  const int n = std::clamp(scan.count, 0, hal::kMaxRangeRays);
  for (int i = 0; i < n; ++i) {
    const hal::RangeRay& ray = scan.rays[static_cast<std::size_t>(i)];
    if (!ray.valid || !std::isfinite(ray.range) || !std::isfinite(ray.azimuth) ||
        !std::isfinite(ray.elevation) || ray.range < scan.min_range || ray.range > scan.max_range) {
      continue;
    }
    const double ce = std::cos(ray.elevation);
    const Eigen::Vector3d p_s(ray.range * ce * std::cos(ray.azimuth),
                              ray.range * ce * std::sin(ray.azimuth),
                              ray.range * std::sin(ray.elevation));
    const Eigen::Vector3d p_b = model.base_to_laser * p_s;
    const Eigen::Vector2d p_b2(p_b.x(), p_b.y());
    const double d = control::rectangle_signed_distance(hx, hy, p_b2).distance;
    // Sector by bearing from base_link, so the thinning does not depend on the laser's mount.
    const double bearing = std::atan2(p_b.y(), p_b.x());  // [-π, π]
    int sector =
        static_cast<int>((bearing + std::numbers::pi) / (2.0 * std::numbers::pi) * kSectors);
    sector = std::clamp(sector, 0, kSectors - 1);
    if (d < best[static_cast<std::size_t>(sector)]) {
      best[static_cast<std::size_t>(sector)] = d;
      best_p[static_cast<std::size_t>(sector)] = t + R * p_b2;
    }
  }
  out.count = 0;
  for (int s = 0; s < kSectors; ++s) {
    if (std::isfinite(best[static_cast<std::size_t>(s)])) {
      out.points[static_cast<std::size_t>(out.count++)] = {best_p[static_cast<std::size_t>(s)],
                                                           0.0};
    }
  }
  out.stamp_ns = scan.stamp_ns;
}

}  // namespace orbit::fw
