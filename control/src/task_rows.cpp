#include "orbit/control/task_rows.hpp"

#include <cmath>

namespace orbit::control {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) noexcept {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

}  // namespace

RowValue object_distance(const KinematicState& ks, const Eigen::Vector3d& p_o_w) noexcept {
  const Eigen::Vector3d d = p_o_w - ks.T_w_e.translation();
  const double r = d.norm();
  RowValue row;
  row.value = r;
  if (r > 0.0) {
    row.gradient = -(d / r).transpose() * ks.J_e_w.topRows<3>();
  }
  return row;
}

std::array<RowValue, 2> object_bearing(const KinematicState& ks,
                                       const Eigen::Vector3d& p_o_w) noexcept {
  const Eigen::Matrix3d R_w_e = ks.T_w_e.linear();
  const Eigen::Vector3d d = p_o_w - ks.T_w_e.translation();
  const double r = d.norm();
  std::array<RowValue, 2> rows{};
  if (!(r > 0.0)) {
    return rows;
  }
  const Eigen::Vector3d s = R_w_e.transpose() * d / r;
  // Rate of d in {e}: the object is fixed, the camera moves with v and turns with ω (world).
  const Eigen::Matrix<double, 3, kDofs> dd_e =
      R_w_e.transpose() * (skew(d) * ks.J_e_w.bottomRows<3>() - ks.J_e_w.topRows<3>());
  const Eigen::Matrix<double, 3, kDofs> ds =
      (Eigen::Matrix3d::Identity() - s * s.transpose()) * dd_e / r;
  for (int k = 0; k < 2; ++k) {
    rows[k].value = s(k + 1);
    rows[k].gradient = ds.row(k + 1);
  }
  return rows;
}

RowValue line_of_sight_roll(const KinematicState& ks) noexcept {
  const Eigen::Vector3d y_e = ks.T_w_e.linear().col(1);
  RowValue row;
  row.value = y_e.z();
  row.gradient = y_e.cross(Eigen::Vector3d::UnitZ()).transpose() * ks.J_e_w.bottomRows<3>();
  return row;
}

Eigen::Matrix<double, 6, kDofs> camera_twist_rows(const KinematicState& ks) noexcept {
  const Eigen::Matrix3d R_e_w_t = ks.T_w_e.linear().transpose();
  Eigen::Matrix<double, 6, kDofs> rows;
  rows.topRows<3>() = R_e_w_t * ks.J_e_w.topRows<3>();
  rows.bottomRows<3>() = R_e_w_t * ks.J_e_w.bottomRows<3>();
  return rows;
}

double view_error(const KinematicState& ks, const Eigen::Vector3d& p_o_w) noexcept {
  // atan2 of |sin| and cos stays accurate near 0, where acos(cos) loses half the digits.
  const Eigen::Vector3d d = p_o_w - ks.T_w_e.translation();
  const Eigen::Vector3d x_e = ks.T_w_e.linear().col(0);
  return std::atan2(x_e.cross(d).norm(), x_e.dot(d));
}

}  // namespace orbit::control
