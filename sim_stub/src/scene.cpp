#include "orbit/sim/scene.hpp"

#include <cmath>

namespace orbit::sim {

SceneResult Scene::set_cube(const Cube& cube) noexcept {
  if (!cube.center.allFinite() || !std::isfinite(cube.yaw) || !std::isfinite(cube.edge) ||
      cube.edge <= 0.0) {
    return SceneResult::invalid;
  }
  cube_ = cube;
  has_cube_ = true;
  return SceneResult::ok;
}

SceneResult Scene::add_point_obstacle(const PointObstacle& p) noexcept {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
    return SceneResult::invalid;
  }
  if (point_count_ >= kMaxPointObstacles) {
    return SceneResult::full;
  }
  points_[static_cast<std::size_t>(point_count_++)] = p;
  return SceneResult::ok;
}

SceneResult Scene::add_cylinder(const Cylinder& c) noexcept {
  // height may be +inf (no top), never NaN or <= 0.
  if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.radius) || c.radius <= 0.0 ||
      std::isnan(c.height) || c.height <= 0.0) {
    return SceneResult::invalid;
  }
  if (cylinder_count_ >= kMaxCylinders) {
    return SceneResult::full;
  }
  cylinders_[static_cast<std::size_t>(cylinder_count_++)] = c;
  return SceneResult::ok;
}

}  // namespace orbit::sim
