#include "orbit/control/safety_rows.hpp"

#include <cmath>
#include <limits>

namespace orbit::control {

namespace {

constexpr int kVx = kArmJoints;
constexpr int kVy = kArmJoints + 1;
constexpr int kWz = kArmJoints + 2;

Eigen::Vector2d world_to_base(const BasePose& base, const Eigen::Vector2d& p_w) noexcept {
  const Eigen::Rotation2Dd R(base.theta);
  return R.inverse() * (p_w - Eigen::Vector2d(base.x, base.y));
}

// ḋ for d = sdf_rect(p_b), p_b a world-fixed point seen from the moving base:
// ṗ_b = −v − ω e_z × p_b, so ḋ = nᵀ ṗ_b.
RowValue fixed_point_row(const PlanarDistance& pd, const Eigen::Vector2d& p_b) noexcept {
  RowValue row;
  row.value = pd.distance;
  row.gradient(kVx) = -pd.normal.x();
  row.gradient(kVy) = -pd.normal.y();
  row.gradient(kWz) = pd.normal.x() * p_b.y() - pd.normal.y() * p_b.x();
  return row;
}

}  // namespace

RowValue point_altitude(const KinematicState& ks, const Eigen::Vector3d& p_link5) noexcept {
  const Eigen::Vector3d p_b = ks.arm.link[kArmJoints - 1] * p_link5;
  WholeBodyJacobian J;
  whole_body_jacobian_world(ks.arm, ks.base, p_b, J);
  RowValue row;
  row.value = (ks.T_w_b * p_b).z();
  row.gradient = J.row(2);
  return row;
}

RowValue base_circle_distance(const BasePose& base, double hx, double hy,
                              const Eigen::Vector2d& p_w, double radius) noexcept {
  const Eigen::Vector2d p_b = world_to_base(base, p_w);
  PlanarDistance pd = rectangle_signed_distance(hx, hy, p_b);
  pd.distance -= radius;
  return fixed_point_row(pd, p_b);
}

RowValue base_polygon_distance(const BasePose& base, double hx, double hy,
                               const ConvexPolygon& polygon_w) noexcept {
  RowValue best;
  best.value = std::numeric_limits<double>::infinity();
  // Obstacle vertices against the footprint.
  for (int i = 0; i < polygon_w.count; ++i) {
    const Eigen::Vector2d p_b = world_to_base(base, polygon_w.vertex[i]);
    const PlanarDistance pd = rectangle_signed_distance(hx, hy, p_b);
    if (pd.distance < best.value) {
      best = fixed_point_row(pd, p_b);
    }
  }
  // Footprint corners against the obstacle: c_w = t + R c_b moves with the base,
  // ċ_w = R (v + ω e_z × c_b), so ḋ = n_bᵀ (v + ω e_z × c_b) with n_b = Rᵀ n_w.
  const Eigen::Rotation2Dd R(base.theta);
  const double corners[4][2] = {{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}};
  for (const auto& c : corners) {
    const Eigen::Vector2d c_b(c[0], c[1]);
    const Eigen::Vector2d c_w = Eigen::Vector2d(base.x, base.y) + R * c_b;
    const PlanarDistance pd = polygon_signed_distance(polygon_w, c_w);
    if (pd.distance < best.value) {
      const Eigen::Vector2d n_b = R.inverse() * pd.normal;
      best = RowValue{};
      best.value = pd.distance;
      best.gradient(kVx) = n_b.x();
      best.gradient(kVy) = n_b.y();
      best.gradient(kWz) = -n_b.x() * c_b.y() + n_b.y() * c_b.x();
    }
  }
  return best;
}

}  // namespace orbit::control
