#include "orbit/sim/ray_cast.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace orbit::sim {

namespace {

// Intersects the running parameter interval [t_lo, t_hi] with the slab lo <= o + t d <= hi of one
// axis. Returns false when the interval becomes empty. d == 0 is handled explicitly: dividing by
// it could produce 0 * inf = NaN when the origin lies exactly on a slab plane.
bool clip_slab(double o, double d, double lo, double hi, double& t_lo, double& t_hi) noexcept {
  if (d == 0.0) {
    return o >= lo && o <= hi;
  }
  double t0 = (lo - o) / d;
  double t1 = (hi - o) / d;
  if (t0 > t1) {
    std::swap(t0, t1);
  }
  t_lo = std::max(t_lo, t0);
  t_hi = std::min(t_hi, t1);
  return t_lo <= t_hi;
}

// The first t >= 0 of a ray's inside-interval [t_lo, t_hi], or kNoHit.
double first_hit(double t_lo, double t_hi) noexcept {
  if (t_hi < 0.0) {
    return kNoHit;
  }
  return std::max(t_lo, 0.0);
}

}  // namespace

double ray_box(const Ray& ray, const Eigen::Vector3d& center, const Eigen::Vector3d& half,
               double yaw) noexcept {
  // Express the ray in the box frame: rotate by -yaw about z around the centre.
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const Eigen::Vector3d p = ray.origin - center;
  const Eigen::Vector3d o(c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z());
  const Eigen::Vector3d d(c * ray.direction.x() + s * ray.direction.y(),
                          -s * ray.direction.x() + c * ray.direction.y(), ray.direction.z());
  double t_lo = -kNoHit;
  double t_hi = kNoHit;
  for (int i = 0; i < 3; ++i) {
    if (!clip_slab(o[i], d[i], -half[i], half[i], t_lo, t_hi)) {
      return kNoHit;
    }
  }
  return first_hit(t_lo, t_hi);
}

double ray_vertical_cylinder(const Ray& ray, double cx, double cy, double r, double z_lo,
                             double z_hi) noexcept {
  double t_lo = -kNoHit;
  double t_hi = kNoHit;
  if (!clip_slab(ray.origin.z(), ray.direction.z(), z_lo, z_hi, t_lo, t_hi)) {
    return kNoHit;
  }

  // Lateral surface: |(o + t d)_xy - c|^2 <= r^2, i.e. a t^2 + 2 b t + k <= 0.
  const double ox = ray.origin.x() - cx;
  const double oy = ray.origin.y() - cy;
  const double dx = ray.direction.x();
  const double dy = ray.direction.y();
  const double a = dx * dx + dy * dy;
  const double b = ox * dx + oy * dy;
  const double k = ox * ox + oy * oy - r * r;
  if (a == 0.0) {
    // Vertical ray: inside the disc for all t, or never.
    if (k > 0.0) {
      return kNoHit;
    }
  } else {
    const double disc = b * b - a * k;
    if (disc < 0.0) {
      return kNoHit;
    }
    // Stable roots: q = -(b + sign(b) sqrt(disc)); t = q / a and k / q.
    const double sq = std::sqrt(disc);
    const double q = (b >= 0.0) ? -(b + sq) : -(b - sq);
    double t0 = 0.0;
    double t1 = 0.0;
    if (q == 0.0) {
      // b == 0 and disc == 0: the ray grazes the circle at t = 0 only.
      t0 = t1 = 0.0;
    } else {
      t0 = q / a;
      t1 = k / q;
      if (t0 > t1) {
        std::swap(t0, t1);
      }
    }
    t_lo = std::max(t_lo, t0);
    t_hi = std::min(t_hi, t1);
    if (t_lo > t_hi) {
      return kNoHit;
    }
  }
  return first_hit(t_lo, t_hi);
}

double ray_floor(const Ray& ray) noexcept {
  if (ray.origin.z() <= 0.0) {
    return 0.0;
  }
  if (ray.direction.z() >= 0.0) {
    return kNoHit;
  }
  return -ray.origin.z() / ray.direction.z();
}

RayHit cast_ray(const Scene& scene, const Ray& ray, double max_range) noexcept {
  RayHit best;
  const auto consider = [&](double t, HitKind kind, int index) {
    if (t <= max_range && t < best.distance) {
      best.distance = t;
      best.kind = kind;
      best.index = index;
    }
  };
  if (scene.floor_enabled()) {
    consider(ray_floor(ray), HitKind::floor, -1);
  }
  if (scene.has_cube()) {
    const Cube& cube = scene.cube();
    const double h = 0.5 * cube.edge;
    consider(ray_box(ray, cube.center, Eigen::Vector3d(h, h, h), cube.yaw), HitKind::cube, -1);
  }
  for (int i = 0; i < scene.cylinder_count(); ++i) {
    const Cylinder& c = scene.cylinder(i);
    consider(ray_vertical_cylinder(ray, c.x, c.y, c.radius, 0.0, c.height), HitKind::cylinder, i);
  }
  for (int i = 0; i < scene.point_count(); ++i) {
    const PointObstacle& p = scene.point(i);
    consider(ray_vertical_cylinder(ray, p.x, p.y, kPointPoleRadius, 0.0, kInfiniteHeight),
             HitKind::point_pole, i);
  }
  if (best.kind == HitKind::none) {
    best.distance = kNoHit;
  }
  return best;
}

}  // namespace orbit::sim
