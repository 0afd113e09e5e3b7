#include "orbit/control/orbit_controller.hpp"

#include <algorithm>

namespace orbit::control {

void OrbitController::set_r_d(double r_d) noexcept {
  r_d_ = std::clamp(r_d, params_.r_min, params_.r_max);
}

void OrbitController::engage(const KinematicState& ks, const Eigen::Vector3d& pivot_w) noexcept {
  set_r_d((pivot_w - ks.T_w_e.translation()).norm());
}

void OrbitController::build_tasks(const KinematicState& ks, const Eigen::Vector3d& pivot_w,
                                  const OrbitCommand& cmd, TaskSet& tasks) noexcept {
  const double r_d_before = r_d_;
  set_r_d(r_d_ + cmd.dolly_rate * params_.period);
  const double r_d_rate = (r_d_ - r_d_before) / params_.period;  // 0 when clamped

  const RowValue f1 = object_distance(ks, pivot_w);
  const auto f2 = object_bearing(ks, pivot_w);
  const RowValue f3 = line_of_sight_roll(ks);
  const auto twist = camera_twist_rows(ks);

  tasks.add(f1.gradient, feedback_rate(f1.value, r_d_, params_.k_e, r_d_rate), params_.w_distance);
  for (const RowValue& b : f2) {
    tasks.add(b.gradient, feedback_rate(b.value, 0.0, params_.k_e), params_.w_bearing);
  }
  tasks.add(f3.gradient, feedback_rate(f3.value, 0.0, params_.k_e), params_.w_roll);
  tasks.add(twist.row(1), cmd.vy, params_.w_velocity);
  tasks.add(twist.row(2), cmd.vz, params_.w_velocity);

  errors_.r = f1.value;
  errors_.r_d = r_d_;
  errors_.bearing_y = f2[0].value;
  errors_.bearing_z = f2[1].value;
  errors_.view_error = view_error(ks, pivot_w);
  errors_.roll = f3.value;
}

void PanController::build_tasks(const KinematicState& ks, const Twist& twist_e,
                                TaskSet& tasks) const noexcept {
  const auto twist = camera_twist_rows(ks);
  for (int k = 0; k < 6; ++k) {
    tasks.add(twist.row(k), twist_e(k), params_.w_pan);
  }
}

}  // namespace orbit::control
