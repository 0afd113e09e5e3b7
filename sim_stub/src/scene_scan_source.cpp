// Scene ray casting as a SCIP scan source (see scene_scan_source.hpp).
#include "orbit/sim/scene_scan_source.hpp"

#include <cmath>
#include <numbers>
#include <utility>

#include "orbit/sim/ray_cast.hpp"
#include "orbit/sim/sim_range_sensors.hpp"

namespace orbit::sim {

SceneScanSource::SceneScanSource(const Scene& scene, const hal::scip::Parameters& params,
                                 PoseFunction pose)
    : scene_(scene), params_(params), pose_(std::move(pose)) {}

void SceneScanSource::begin_scan(std::int64_t t_ns) {
  T_w_l_ = pose_ ? pose_(t_ns) : Eigen::Isometry3d::Identity();
}

std::uint32_t SceneScanSource::range_mm(std::uint32_t step, std::int64_t /*t_ns*/) {
  if (params_.ares == 0) {
    return 0;
  }
  const double bearing = (static_cast<double>(step) - static_cast<double>(params_.afrt)) * 2.0 *
                         std::numbers::pi / static_cast<double>(params_.ares);
  Ray ray;
  ray.origin = T_w_l_.translation();
  ray.direction = T_w_l_.linear() * ray_direction(bearing, 0.0);
  const double max_m = static_cast<double>(params_.dmax_mm) * 1e-3;
  const RayHit hit = cast_ray(scene_, ray, max_m);
  if (hit.kind == HitKind::none) {
    return 0;
  }
  const double mm = std::round(hit.distance * 1e3);
  if (mm < static_cast<double>(params_.dmin_mm) || mm > static_cast<double>(params_.dmax_mm)) {
    return 0;
  }
  return static_cast<std::uint32_t>(mm);
}

}  // namespace orbit::sim
