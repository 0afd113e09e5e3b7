// Forward kinematics and geometric Jacobian of the youBot arm, in base_link.
//
// URDF semantics: a joint frame coincides with its child link frame, and the child link's pose in
// the parent link is origin * Rot(axis, q). So arm_link_i = arm_link_{i-1} * origin_i * Rot(axis_i,
// q_i), the joint axis in base_link is R(arm_link_i) * axis_i and it passes through arm_link_i's
// origin (rotation about the axis does not move the origin).
#include "orbit/control/arm_kinematics.hpp"

namespace orbit::control {

void arm_forward_kinematics(const ArmModel& model, const ArmVector& q, ArmWorkspace& ws) noexcept {
  Eigen::Isometry3d T = model.base_to_link0;
  for (int i = 0; i < kArmJoints; ++i) {
    const ArmJointModel& joint = model.joints[static_cast<std::size_t>(i)];
    T = T * joint.origin;
    T.rotate(Eigen::AngleAxisd(q[i], joint.axis));
    ws.link[static_cast<std::size_t>(i)] = T;
    ws.axis[static_cast<std::size_t>(i)] = T.linear() * joint.axis;
  }
  ws.palm = T * model.link5_to_palm;
  ws.camera = T * model.link5_to_camera;
}

void arm_jacobian(const ArmWorkspace& ws, const Eigen::Vector3d& p_base, ArmJacobian& J) noexcept {
  // Revolute joint i moves a point p on a later link with a_i x (p - o_i) and turns it with a_i.
  for (int i = 0; i < kArmJoints; ++i) {
    const Eigen::Vector3d& a = ws.axis[static_cast<std::size_t>(i)];
    const Eigen::Vector3d o = ws.link[static_cast<std::size_t>(i)].translation();
    J.block<3, 1>(0, i) = a.cross(p_base - o);
    J.block<3, 1>(3, i) = a;
  }
}

void arm_camera_jacobian(const ArmWorkspace& ws, ArmJacobian& J) noexcept {
  arm_jacobian(ws, ws.camera.translation(), J);
}

}  // namespace orbit::control
