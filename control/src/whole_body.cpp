// Whole-body Jacobians; the conventions are documented in whole_body.hpp.
#include "orbit/control/whole_body.hpp"

namespace orbit::control {

Eigen::Matrix3d base_rotation_in_world(const BasePose& pose) noexcept {
  return Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Isometry3d base_link_in_world(const BasePose& pose, double base_link_height) noexcept {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = base_rotation_in_world(pose);
  T.translation() = Eigen::Vector3d(pose.x, pose.y, base_link_height);
  return T;
}

void whole_body_jacobian_base(const ArmWorkspace& ws, const Eigen::Vector3d& p_base,
                              WholeBodyJacobian& J) noexcept {
  ArmJacobian J_arm;
  arm_jacobian(ws, p_base, J_arm);
  J.leftCols<kArmJoints>() = J_arm;
  // Base translation moves every point alike; base rotation about base z (through base_link's
  // origin) moves p with e_z x p_b and turns the link about z.
  J.col(kArmJoints + 0) << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  J.col(kArmJoints + 1) << 0.0, 1.0, 0.0, 0.0, 0.0, 0.0;
  J.col(kArmJoints + 2) << -p_base.y(), p_base.x(), 0.0, 0.0, 0.0, 1.0;
}

void whole_body_jacobian_world(const ArmWorkspace& ws, const BasePose& pose,
                               const Eigen::Vector3d& p_base, WholeBodyJacobian& J) noexcept {
  WholeBodyJacobian J_b;
  whole_body_jacobian_base(ws, p_base, J_b);
  const Eigen::Matrix3d R = base_rotation_in_world(pose);
  J.topRows<3>().noalias() = R * J_b.topRows<3>();
  J.bottomRows<3>().noalias() = R * J_b.bottomRows<3>();
}

void whole_body_camera_jacobian_base(const ArmWorkspace& ws, WholeBodyJacobian& J) noexcept {
  whole_body_jacobian_base(ws, ws.camera.translation(), J);
}

void whole_body_camera_jacobian_world(const ArmWorkspace& ws, const BasePose& pose,
                                      WholeBodyJacobian& J) noexcept {
  whole_body_jacobian_world(ws, pose, ws.camera.translation(), J);
}

}  // namespace orbit::control
