// Ray casting against the scene's primitives. Pure functions of their arguments: no state.
//
// Convention for every primitive: a ray o + t d (d a unit vector, t >= 0) hits at the smallest
// t >= 0 at which it is inside or on the solid; a ray that starts inside a solid hits at t = 0
// (a sensor buried in an object measures nothing useful, and 0 is below every minimum range, so
// such a reading comes out invalid). No hit: kNoHit (+inf).
#pragma once

#include <limits>

#include <Eigen/Core>

#include "orbit/sim/scene.hpp"

namespace orbit::sim {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit length
};

// Box of half-extents `half` centred at `center`, rotated by `yaw` about world z (slab method in
// the box frame).
double ray_box(const Ray& ray, const Eigen::Vector3d& center, const Eigen::Vector3d& half,
               double yaw) noexcept;

// Vertical cylinder: axis through (cx, cy), radius r, z in [z_lo, z_hi] (either may be infinite).
// Caps are flat discs.
double ray_vertical_cylinder(const Ray& ray, double cx, double cy, double r, double z_lo,
                             double z_hi) noexcept;

// The floor as the solid half-space z <= 0.
double ray_floor(const Ray& ray) noexcept;

// What a scene ray hit, for tests and for diagnosing a reading.
enum class HitKind { none, floor, cube, cylinder, point_pole };

struct RayHit {
  double distance = kNoHit;  // m along the ray, <= max_range; kNoHit if none
  HitKind kind = HitKind::none;
  int index = -1;  // which cylinder / point obstacle
};

// Nearest hit over everything in the scene with distance <= max_range.
// Loops over at most kMaxCylinders + kMaxPointObstacles + 2 primitives.
RayHit cast_ray(const Scene& scene, const Ray& ray, double max_range) noexcept;

}  // namespace orbit::sim
