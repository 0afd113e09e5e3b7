// The simulated world: the floor z = 0, one cube object, point obstacles and vertical cylinders.
// World frame: z up, the floor is the plane z = 0; base_link moves on it (see simulator.hpp).
// Fixed capacities (DESIGN §3): adding beyond them fails at set-up, never later.
#pragma once

#include <array>
#include <limits>

#include <Eigen/Core>

namespace orbit::sim {

inline constexpr int kMaxPointObstacles = 32;
inline constexpr int kMaxCylinders = 16;

// Point obstacles are what the controller receives as obstacle points (x, y on the floor). The
// range sensors cannot see a mathematical point, so the ray caster models each one as a thin
// vertical pole of this radius, standing on the floor, of unbounded height.
inline constexpr double kPointPoleRadius = 0.01;  // m

inline constexpr double kInfiniteHeight = std::numeric_limits<double>::infinity();

// The object to orbit: a cube resting anywhere (the centre need not be edge/2 above the floor),
// rotated by yaw about the world z axis through its centre.
struct Cube {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // m, world
  double edge = 0.1;                                 // m, > 0
  double yaw = 0.0;                                  // rad
};

struct PointObstacle {
  double x = 0.0;  // m, world
  double y = 0.0;
};

// A vertical cylinder standing on the floor: the solid {(x, y, z): |(x, y) - c| <= r, 0 <= z <= h}.
// height = kInfiniteHeight: no top (a pillar, a wall segment, a table leg seen from the base).
struct Cylinder {
  double x = 0.0;  // m, world, axis position
  double y = 0.0;
  double radius = 0.1;              // m, > 0
  double height = kInfiniteHeight;  // m, > 0
};

// Outcome of a set-up call. Set-up code must check it (a scenario silently missing an obstacle
// would make a safety test pass for the wrong reason).
enum class SceneResult { ok, full, invalid };

class Scene {
 public:
  // The cube is optional: has_cube() is false until set_cube succeeds.
  [[nodiscard]] SceneResult set_cube(const Cube& cube) noexcept;
  void clear_cube() noexcept { has_cube_ = false; }
  [[nodiscard]] SceneResult add_point_obstacle(const PointObstacle& p) noexcept;
  [[nodiscard]] SceneResult add_cylinder(const Cylinder& c) noexcept;
  void clear_obstacles() noexcept {
    point_count_ = 0;
    cylinder_count_ = 0;
  }
  // The floor takes part in ray casting unless disabled (a test of one primitive alone).
  void set_floor_enabled(bool on) noexcept { floor_enabled_ = on; }

  bool has_cube() const noexcept { return has_cube_; }
  const Cube& cube() const noexcept { return cube_; }
  int point_count() const noexcept { return point_count_; }
  const PointObstacle& point(int i) const noexcept { return points_[static_cast<std::size_t>(i)]; }
  int cylinder_count() const noexcept { return cylinder_count_; }
  const Cylinder& cylinder(int i) const noexcept { return cylinders_[static_cast<std::size_t>(i)]; }
  bool floor_enabled() const noexcept { return floor_enabled_; }

 private:
  Cube cube_{};
  bool has_cube_ = false;
  std::array<PointObstacle, kMaxPointObstacles> points_{};
  int point_count_ = 0;
  std::array<Cylinder, kMaxCylinders> cylinders_{};
  int cylinder_count_ = 0;
  bool floor_enabled_ = true;
};

}  // namespace orbit::sim
