#include "orbit/control/kinematic_state.hpp"

#include <cmath>

namespace orbit::control {

void compute_kinematic_state(const RobotModel& model, const RobotState& s,
                             KinematicState& ks) noexcept {
  ks.base = s.base;
  arm_forward_kinematics(model.arm, s.q, ks.arm);
  ks.T_w_b = base_link_in_world(s.base, model.base_link_height);
  ks.T_w_e = ks.T_w_b * ks.arm.camera;
  whole_body_camera_jacobian_world(ks.arm, s.base, ks.J_e_w);
}

RobotState advance(const RobotState& s, const ControlVector& u, double h) noexcept {
  RobotState out = s;
  out.q += h * u.head<kArmJoints>();
  const double c = std::cos(s.base.theta);
  const double sn = std::sin(s.base.theta);
  const double vx = u(kArmJoints + 0);
  const double vy = u(kArmJoints + 1);
  out.base.x += h * (c * vx - sn * vy);
  out.base.y += h * (sn * vx + c * vy);
  out.base.theta += h * u(kArmJoints + 2);
  return out;
}

}  // namespace orbit::control
