// Planar signed distances between the base footprint (a rectangle centred on base_link) and
// obstacles on the floor: points, circles (vertical cylinders) and convex polygons (the object's
// footprint). Negative inside. Used by the base-obstacle safety rows (paper f5, made 2-D).
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace orbit::control {

struct PlanarDistance {
  double distance = 0.0;                              // signed, m
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  // ∂distance/∂p: unit, pointing away
};

// Signed distance of point p from the axis-aligned rectangle [-hx, hx] × [-hy, hy].
PlanarDistance rectangle_signed_distance(double hx, double hy, const Eigen::Vector2d& p) noexcept;

inline constexpr int kMaxPolygonVertices = 8;

// A convex polygon, vertices counter-clockwise.
struct ConvexPolygon {
  std::array<Eigen::Vector2d, kMaxPolygonVertices> vertex{};
  int count = 0;
};

// Signed distance of point p from the polygon (exact: nearest edge outside, -nearest edge inside).
PlanarDistance polygon_signed_distance(const ConvexPolygon& polygon,
                                       const Eigen::Vector2d& p) noexcept;

// A square of half-edge h centred at c and turned by yaw, as a polygon (the cube's footprint).
ConvexPolygon square_polygon(const Eigen::Vector2d& c, double h, double yaw) noexcept;

}  // namespace orbit::control
