#include "orbit/control/footprint_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace orbit::control {

PlanarDistance rectangle_signed_distance(double hx, double hy, const Eigen::Vector2d& p) noexcept {
  const Eigen::Vector2d q(std::abs(p.x()) - hx, std::abs(p.y()) - hy);
  const Eigen::Vector2d sign(p.x() < 0.0 ? -1.0 : 1.0, p.y() < 0.0 ? -1.0 : 1.0);
  PlanarDistance out;
  if (q.x() > 0.0 || q.y() > 0.0) {
    const Eigen::Vector2d outside = q.cwiseMax(0.0);
    out.distance = outside.norm();
    out.normal = sign.cwiseProduct(outside) / out.distance;
  } else if (q.x() > q.y()) {  // inside: the nearest face is the one with the smaller depth
    out.distance = q.x();
    out.normal = Eigen::Vector2d(sign.x(), 0.0);
  } else {
    out.distance = q.y();
    out.normal = Eigen::Vector2d(0.0, sign.y());
  }
  return out;
}

PlanarDistance polygon_signed_distance(const ConvexPolygon& polygon,
                                       const Eigen::Vector2d& p) noexcept {
  PlanarDistance out;
  out.distance = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (int i = 0; i < polygon.count; ++i) {
    const Eigen::Vector2d& a = polygon.vertex[i];
    const Eigen::Vector2d& b = polygon.vertex[(i + 1) % polygon.count];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    if (!(len2 > 0.0)) {
      continue;
    }
    // Counter-clockwise: the interior is on the left of every edge.
    if (ab.x() * (p.y() - a.y()) - ab.y() * (p.x() - a.x()) < 0.0) {
      inside = false;
    }
    const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    const Eigen::Vector2d away = p - (a + t * ab);
    const double dist = away.norm();
    if (dist < out.distance) {
      out.distance = dist;
      // On the edge itself the outward edge normal is the gradient.
      out.normal = dist > 0.0 ? Eigen::Vector2d(away / dist)
                              : Eigen::Vector2d(ab.y(), -ab.x()) / std::sqrt(len2);
    }
  }
  if (inside) {
    out.distance = -out.distance;
    out.normal = -out.normal;
  }
  return out;
}

ConvexPolygon square_polygon(const Eigen::Vector2d& c, double h, double yaw) noexcept {
  const Eigen::Rotation2Dd R(yaw);
  ConvexPolygon poly;
  poly.count = 4;
  const double corners[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int i = 0; i < 4; ++i) {
    poly.vertex[i] = c + R * Eigen::Vector2d(corners[i][0], corners[i][1]);
  }
  return poly;
}

}  // namespace orbit::control
